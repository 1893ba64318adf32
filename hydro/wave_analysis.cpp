// Wave record analysis: zero-up-crossings, harmonic least squares, Goda & Suzuki separation.
#include "hydro/wave_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace kelp::hydro {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

CrossingStats zero_crossing_stats(const std::vector<double>& t, const std::vector<double>& eta,
                                  double t0, double t1) {
  if (t.size() != eta.size())
    throw std::invalid_argument("zero_crossing_stats: t and eta differ in length");
  CrossingStats s;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t0 && t[i] <= t1 && std::isfinite(eta[i]))
      idx.push_back(i);
  }
  if (idx.size() < 3)
    return s;
  double mean = 0;
  for (std::size_t i : idx)
    mean += eta[i];
  mean /= static_cast<double>(idx.size());
  s.mean = mean;
  std::vector<double> tc;       // up-crossing times
  std::vector<std::size_t> kc;  // position in idx just after the crossing
  for (std::size_t m = 1; m < idx.size(); ++m) {
    const double a = eta[idx[m - 1]] - mean, b = eta[idx[m]] - mean;
    if (a < 0 && b >= 0) {
      const double ta = t[idx[m - 1]], tb = t[idx[m]];
      tc.push_back(ta + (tb - ta) * (-a) / (b - a));
      kc.push_back(m);
    }
  }
  if (tc.size() < 2)
    return s;
  double hmin = 1e300, hmax = 0;
  for (std::size_t w = 0; w + 1 < tc.size(); ++w) {
    double mx = -1e300, mn = 1e300;
    for (std::size_t m = kc[w]; m < kc[w + 1]; ++m) {
      mx = std::max(mx, eta[idx[m]] - mean);
      mn = std::min(mn, eta[idx[m]] - mean);
    }
    s.crest += mx;
    s.trough += mn;
    s.height += mx - mn;
    hmin = std::min(hmin, mx - mn);
    hmax = std::max(hmax, mx - mn);
  }
  s.waves = static_cast<int>(tc.size() - 1);
  const double n = s.waves;
  s.crest /= n;
  s.trough /= n;
  s.height /= n;
  s.period = (tc.back() - tc.front()) / n;
  s.height_spread = (hmax - hmin) / s.height;
  return s;
}

std::vector<std::complex<double>> harmonic_fit(const std::vector<double>& t,
                                               const std::vector<double>& y, double omega,
                                               int harmonics, double t0, double t1) {
  if (t.size() != y.size() || harmonics < 0)
    throw std::invalid_argument("harmonic_fit: t and y differ in length or harmonics < 0");
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t0 && t[i] <= t1 && std::isfinite(y[i]))
      idx.push_back(i);
  }
  const int ncol = 1 + 2 * harmonics;
  if (static_cast<int>(idx.size()) < 2 * ncol) {
    throw std::invalid_argument("harmonic_fit: " + std::to_string(idx.size()) +
                                " samples in the window, need >= " + std::to_string(2 * ncol));
  }
  Eigen::MatrixXd a(static_cast<Eigen::Index>(idx.size()), ncol);
  Eigen::VectorXd b(static_cast<Eigen::Index>(idx.size()));
  for (std::size_t r = 0; r < idx.size(); ++r) {
    const auto row = static_cast<Eigen::Index>(r);
    const double tt = t[idx[r]];
    a(row, 0) = 1.0;
    for (int n = 1; n <= harmonics; ++n) {
      a(row, 2 * n - 1) = std::cos(n * omega * tt);
      a(row, 2 * n) = std::sin(n * omega * tt);
    }
    b(row) = y[idx[r]];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  std::vector<std::complex<double>> z(static_cast<std::size_t>(harmonics) + 1);
  z[0] = c(0);
  for (int n = 1; n <= harmonics; ++n)
    z[static_cast<std::size_t>(n)] = {c(2 * n - 1), c(2 * n)};
  return z;
}

HarmonicComparison compare_harmonics(const std::vector<double>& t, const std::vector<double>& y,
                                     const std::vector<double>& target, double omega, double t0,
                                     double t1) {
  if (target.size() != t.size())
    throw std::invalid_argument("compare_harmonics: t and target differ in length");
  const auto zm = harmonic_fit(t, y, omega, 3, t0, t1);
  const auto zt = harmonic_fit(t, target, omega, 3, t0, t1);
  HarmonicComparison c;
  c.amplitude1 = std::abs(zm[1]);
  c.target1 = std::abs(zt[1]);
  // Re(Z exp(-i omega t)): a lag tau gives Z_measured = Z_target exp(i omega tau).
  c.phase1_deg = std::arg(zm[1] / zt[1]) * 180.0 / kPi;
  c.amplitude2 = std::abs(zm[2]);
  c.target2 = std::abs(zt[2]);
  c.mean = zm[0].real();
  const double period = 2 * kPi / omega;
  const auto mean_over = [&](double a, double b) {
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= a && t[i] < b && std::isfinite(y[i])) {
        sum += y[i];
        ++n;
      }
    }
    return n > 0 ? sum / n : 0.0;
  };
  c.mean_drift = mean_over(t1 - period, t1) - mean_over(t0, t0 + period);
  return c;
}

ReflectionSplit goda_suzuki(std::complex<double> z1, double x1, std::complex<double> z2, double x2,
                            double k) {
  const double s = std::sin(k * (x2 - x1));
  const double ratio = std::abs(x2 - x1) * k / (2 * kPi);  // separation / wavelength
  const double frac = ratio - std::floor(ratio + 1e-300);
  if (std::abs(s) < 1e-12 || frac < 0.05 || (frac > 0.45 && frac < 0.55) || frac > 0.95) {
    throw std::invalid_argument(
        "goda_suzuki: gauge separation / wavelength = " + std::to_string(ratio) +
        " is too close to a multiple of 1/2 (need 0.05-0.45 mod 0.5)");
  }
  // [e^{ikx1} e^{-ikx1}; e^{ikx2} e^{-ikx2}] [I; R] = [z1; z2], determinant -2i sin(k(x2-x1)).
  const std::complex<double> i1 = std::polar(1.0, k * x1), i2 = std::polar(1.0, k * x2);
  const std::complex<double> det = i1 / i2 - i2 / i1;
  const std::complex<double> inc = (z1 / i2 - z2 / i1) / det;
  const std::complex<double> ref = (i1 * z2 - i2 * z1) / det;
  return {std::abs(inc), std::abs(ref), inc, ref};
}

}  // namespace kelp::hydro
