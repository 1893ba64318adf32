// Piston wavemaker theory: Biesel transfer, the second-order paddle term (the complete theory
// with evanescent modes, and Madsen's 1971 long-wave form), ramp,
// validity warnings, JONSWAP irregular sea (peak-enhanced Pierson-Moskowitz) and its first-order
// paddle motion.
#include "hydro/wavemaker.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace kelp::hydro {

namespace {
constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
}  // namespace

double biesel_piston_transfer(double kh) {
  if (!(kh > 0.0))
    throw std::invalid_argument("biesel_piston_transfer: kh must be > 0 (got " + fmt(kh) + ")");
  if (kh > 20.0)
    return 2.0;  // sinh^2 / (sinh cosh) -> 1 to double precision; avoids overflow
  const double s = std::sinh(kh), c = std::cosh(kh);
  return 2.0 * s * s / (s * c + kh);
}

double madsen_piston_second_order(double height, double k, double depth) {
  const double kh = k * depth;
  const double s = std::sinh(kh);
  return height * height / (32.0 * depth) *
         (3.0 * std::cosh(kh) / (s * s * s) - 2.0 / biesel_piston_transfer(kh));
}

namespace {
using Complex = std::complex<double>;

// int_0^h cosh(a s) cosh(b s) ds for complex a, b.
Complex cosh_product_integral(Complex a, Complex b, double h) {
  auto sinh_over = [h](Complex c) {
    return std::abs(c) * h < 1e-8 ? Complex(h) : std::sinh(c * h) / c;
  };
  return 0.5 * (sinh_over(a + b) + sinh_over(a - b));
}

// Wave numbers of the linear modes at frequency omega in depth h: the progressive one (real,
// omega^2 = g k tanh kh), then `evanescent` modes k_j = -i kappa_j with kappa_j tan(kappa_j h)
// = -omega^2/g, kappa_j h = j pi - delta_j, delta_j in (0, pi/2), found by bisection on delta.
std::vector<Complex> linear_mode_wave_numbers(double omega, double h, double g, int evanescent) {
  std::vector<Complex> k{Complex(wave_number(omega, h, g), 0.0)};
  const double c = omega * omega * h / g;
  for (int j = 1; j <= evanescent; ++j) {
    const double jpi = j * kPi;
    // f(delta) = c - (j pi - delta) tan(delta): c > 0 at delta -> 0, -inf at delta -> pi/2.
    double lo = 0.0, hi = 0.5 * kPi;
    for (int it = 0; it < 200 && hi - lo > 1e-16 * jpi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (c - (jpi - mid) * std::tan(mid) > 0.0 ? lo : hi) = mid;
    }
    k.emplace_back(0.0, -(jpi - 0.5 * (lo + hi)) / h);
  }
  return k;
}

// The complete theory truncated at n evanescent first-order modes: the free progressive
// second harmonic's complex potential amplitude B (times cosh(k2 (z + h))) a first-order
// paddle of complex displacement amplitude x1 radiates, and the complex paddle amplitude x2
// that cancels it. Time factors exp(i omega t), exp(2 i omega t); real parts are physical.
struct TruncatedSecondOrder {
  Complex free_potential, paddle;
  double k2;
};
TruncatedSecondOrder truncated_second_order(Complex x1, double omega, double h, double g, int n) {
  const std::vector<Complex> k = linear_mode_wave_numbers(omega, h, g, n);
  const double k2 = wave_number(2.0 * omega, h, g);
  // First order: phi = Re sum_j b_j cosh(k_j (z + h)) exp(i omega t - i k_j x), the paddle
  // condition phi_x(0, z) = i omega x1 projected on each mode; a_j = b_j cosh(k_j h) is its
  // value at the surface.
  std::vector<Complex> b(k.size()), a(k.size());
  for (std::size_t j = 0; j < k.size(); ++j) {
    const Complex kj = k[j];
    b[j] = Complex(0, omega) * x1 * (std::sinh(kj * h) / kj) /
           (Complex(0, -1) * kj * cosh_product_integral(kj, kj, h));
    a[j] = b[j] * std::cosh(kj * h);
  }
  const Complex k2c(k2, 0.0);
  const double w2g = omega * omega / g;  // phi_z / phi at the surface, for every mode
  // Paddle condition at 2 omega, projected on cosh(k2 (z + h)): the free modes' x-derivative
  // equals 2 i omega X2 - (X1 phi1_xx) - (the bound parts' x-derivative).
  Complex rhs = 0.0;
  for (std::size_t j = 0; j < k.size(); ++j)  // - X1 phi1_xx at 2 omega: (1/2) x1 k_j^2 b_j
    rhs += 0.5 * x1 * k[j] * k[j] * b[j] * cosh_product_integral(k[j], k2c, h);
  for (std::size_t j = 0; j < k.size(); ++j) {
    for (std::size_t l = 0; l < k.size(); ++l) {
      const Complex kj = k[j], kl = k[l], kb = kj + kl;
      // Free-surface forcing at 2 omega of the pair (j, l): -d/dt |grad phi1|^2 +
      // (1/g) phi1_t d/dz (g phi1_z + phi1_tt), symmetrised in j, l.
      const Complex forcing =
          a[j] * a[l] *
          (Complex(0, -omega) * (-kj * kl + w2g * w2g) +
           Complex(0, omega / (2.0 * g)) * (0.5 * g * (kj * kj + kl * kl) - omega * omega * w2g));
      // Bound part c cosh(kb (z + h)) exp(2 i omega t - i kb x): (g phi_z + phi_tt)(z = 0) =
      // forcing; c stays finite where cosh(kb h) vanishes.
      const Complex c =
          forcing / (g * kb * std::sinh(kb * h) - 4.0 * omega * omega * std::cosh(kb * h));
      rhs += Complex(0, 1) * kb * c * cosh_product_integral(kb, k2c, h);
    }
  }
  const Complex norm = Complex(0, -k2) * cosh_product_integral(k2c, k2c, h);
  const Complex free_potential = rhs / norm;
  // X2's own free wave: 2 i omega x2 projected, sinh(k2 h)/k2, over the same norm.
  const Complex per_x2 = Complex(0, 2.0 * omega) * (std::sinh(k2 * h) / k2) / norm;
  return {free_potential, -free_potential / per_x2, k2};
}
}  // namespace

SecondOrderPistonTheory complete_piston_second_order(double height, double period, double depth,
                                                     double g, int evanescent_modes) {
  if (!(height > 0.0) || !(period > 0.0) || !(depth > 0.0)) {
    throw std::invalid_argument(
        "complete_piston_second_order: height, period and depth must be "
        "> 0 (got H = " +
        fmt(height) + " m, T = " + fmt(period) + " s, h = " + fmt(depth) + " m)");
  }
  if (evanescent_modes < 2) {
    throw std::invalid_argument(
        "complete_piston_second_order: evanescent_modes must be >= 2 (got " +
        std::to_string(evanescent_modes) + ")");
  }
  const double omega = 2.0 * kPi / period;
  const double k = wave_number(omega, depth, g);
  const double stroke = height / biesel_piston_transfer(k * depth);
  const Complex x1(0.0, -0.5 * stroke);  // (S0/2) sin(omega t)
  const TruncatedSecondOrder fine = truncated_second_order(x1, omega, depth, g, evanescent_modes);
  const TruncatedSecondOrder coarse =
      truncated_second_order(x1, omega, depth, g, evanescent_modes / 2);
  // Richardson: the truncation error ~ 1/N, so 2 f(N) - f(N/2) (N/2 rounded down: weights from
  // the actual counts).
  const double n1 = evanescent_modes, n0 = evanescent_modes / 2;
  const auto extrapolate = [&](Complex f, Complex c) { return (n1 * f - n0 * c) / (n1 - n0); };
  const Complex free_potential = extrapolate(fine.free_potential, coarse.free_potential);
  const Complex paddle = extrapolate(fine.paddle, coarse.paddle);
  SecondOrderPistonTheory out;
  // paddle = X2 complex: Re(paddle exp(2 i omega t)) = Re(paddle) cos - Im(paddle) sin.
  out.sin_amplitude = -paddle.imag();
  out.cos_amplitude = paddle.real();
  // Elevation -(1/g) phi_t at the surface: -(2 i omega / g) B cosh(k2 h).
  out.free_wave = Complex(0, -2.0 * omega / g) * free_potential * std::cosh(fine.k2 * depth);
  out.k2 = fine.k2;
  return out;
}

double half_cosine_ramp(double t, double t_ramp) {
  if (t <= 0.0)
    return 0.0;
  if (t >= t_ramp)
    return 1.0;
  return 0.5 * (1.0 - std::cos(kPi * t / t_ramp));
}

double half_cosine_ramp_rate(double t, double t_ramp) {
  if (t <= 0.0 || t >= t_ramp)
    return 0.0;
  return 0.5 * kPi / t_ramp * std::sin(kPi * t / t_ramp);
}

std::vector<std::string> wave_validity_warnings(double height, double period, double depth,
                                                double g) {
  const StokesWave wave(height, period, depth, g);
  std::vector<std::string> out;
  if (wave.ursell() >= kUrsellSecondOrderLimit) {
    out.push_back("Ursell number H L^2/h^3 = " + fmt(wave.ursell()) +
                  " >= 8 pi^2/3 = " + fmt(kUrsellSecondOrderLimit) +
                  ": the wave is beyond second-order Stokes theory (use a cnoidal or "
                  "stream-function wave)");
  }
  const double miche = kMicheSteepness * std::tanh(wave.k() * depth);
  if (wave.steepness() >= miche) {
    out.push_back("steepness H/L = " + fmt(wave.steepness()) +
                  " >= Miche limit 0.142 tanh(kh) = " + fmt(miche) + ": the wave breaks");
  }
  return out;
}

const char* to_string(WaveOrder order) {
  return order == WaveOrder::First ? "first" : "second";
}

RegularPistonWavemaker::RegularPistonWavemaker(double height, double period, double depth,
                                               WaveOrder order, double ramp_periods, double g,
                                               double x_paddle, SecondOrderTheory theory)
    : wave_(height, period, depth, g, x_paddle), order_(order), theory_(theory), g_(g) {
  if (!(ramp_periods >= 0.0)) {
    throw std::invalid_argument("RegularPistonWavemaker: ramp_periods must be >= 0 (got " +
                                fmt(ramp_periods) + ")");
  }
  ramp_time_ = ramp_periods * period;
  transfer_ = biesel_piston_transfer(wave_.k() * depth);
  stroke_ = height / transfer_;
  if (order == WaveOrder::Second) {
    if (theory == SecondOrderTheory::Complete) {
      const SecondOrderPistonTheory complete =
          complete_piston_second_order(height, period, depth, g);
      x2s_ = complete.sin_amplitude;
      x2c_ = complete.cos_amplitude;
    } else {
      x2s_ = madsen_piston_second_order(height, wave_.k(), depth);
    }
  }
}

double RegularPistonWavemaker::second_order_term(double t) const {
  const double w2 = 2.0 * wave_.omega();
  return x2s_ * std::sin(w2 * t) + x2c_ * std::cos(w2 * t);
}

double RegularPistonWavemaker::second_order_term_rate(double t) const {
  const double w2 = 2.0 * wave_.omega();
  return w2 * (x2s_ * std::cos(w2 * t) - x2c_ * std::sin(w2 * t));
}

double RegularPistonWavemaker::displacement(double t) const {
  const double r = half_cosine_ramp(t, ramp_time_);
  const double w = wave_.omega();
  return r * 0.5 * stroke_ * std::sin(w * t) + r * r * second_order_term(t);
}

double RegularPistonWavemaker::velocity(double t) const {
  const double r = half_cosine_ramp(t, ramp_time_);
  const double dr = half_cosine_ramp_rate(t, ramp_time_);
  const double w = wave_.omega();
  const double x1 = 0.5 * stroke_;
  return dr * x1 * std::sin(w * t) + r * x1 * w * std::cos(w * t) +
         2.0 * r * dr * second_order_term(t) + r * r * second_order_term_rate(t);
}

double RegularPistonWavemaker::target_elevation(double x, double t) const {
  const double r = half_cosine_ramp(t, ramp_time_);
  const double first = 0.5 * wave_.height() * std::cos(wave_.phase(x, t));
  const double second = order_ == WaveOrder::Second ? wave_.eta(x, t) - first : 0.0;
  return r * first + r * r * second;
}

double RegularPistonWavemaker::max_excursion() const {
  double m = 0.0;
  const int n = 720;
  for (int i = 0; i < n; ++i) {
    const double th = 2.0 * kPi * i / n;
    m = std::max(m, std::abs(0.5 * stroke_ * std::sin(th) + x2s_ * std::sin(2.0 * th) +
                             x2c_ * std::cos(2.0 * th)));
  }
  return m;
}

std::vector<std::string> RegularPistonWavemaker::warnings() const {
  return wave_validity_warnings(wave_.height(), wave_.period(), wave_.depth(), g_);
}

JonswapSpectrum::JonswapSpectrum(double hs, double tp, double gamma)
    : hs_(hs), tp_(tp), gamma_(gamma) {
  if (!(hs > 0.0) || !(tp > 0.0)) {
    throw std::invalid_argument("JONSWAP: hs and tp must be > 0 (got hs = " + fmt(hs) +
                                " m, tp = " + fmt(tp) + " s)");
  }
  if (!(gamma >= 1.0) || gamma > 20.0)
    throw std::invalid_argument("JONSWAP: gamma must be in [1, 20] (got " + fmt(gamma) + ")");
  // m0 of the shape by Simpson's rule in f over [0.2 fp, 20 fp] plus the f^-5 tail above (below
  // 0.2 fp the shape is < exp(-780)).
  const double fp = 1.0 / tp;
  const int n = 20000;  // even
  const double f0 = 0.2 * fp, f1 = 20.0 * fp, df = (f1 - f0) / n;
  double m0 = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    m0 += w * shape(f0 + i * df);
  }
  m0 *= df / 3.0;
  // Tail beyond f1, where S -> (5/16) Hs^2 fp^4 f^-5: (5/64) Hs^2 (fp/f1)^4.
  m0 += 5.0 / 64.0 * hs * hs * std::pow(fp / f1, 4.0);
  c_ = hs * hs / 16.0 / m0;
}

double JonswapSpectrum::shape(double f) const {
  if (!(f > 0.0))
    return 0.0;
  const double fp = 1.0 / tp_;
  const double x = f / fp;
  const double sigma = x <= 1.0 ? 0.07 : 0.09;
  const double peak = std::pow(gamma_, std::exp(-(x - 1.0) * (x - 1.0) / (2.0 * sigma * sigma)));
  return 5.0 / 16.0 * hs_ * hs_ * std::pow(fp, 4.0) * std::pow(f, -5.0) *
         std::exp(-1.25 * std::pow(x, -4.0)) * peak;
}

double JonswapSpectrum::density(double f) const {
  return c_ * shape(f);
}

JonswapSea::JonswapSea(const JonswapSpec& spec, double depth, double g, double x_paddle)
    : spec_(spec), depth_(depth), x_paddle_(x_paddle) {
  if (!(spec.f_min > 0.0) || !(spec.f_max > spec.f_min) || spec.components < 1) {
    throw std::invalid_argument(
        "JonswapSea: need 0 < f_min < f_max (in units of fp) and components >= 1 (got f_min = " +
        fmt(spec.f_min) + ", f_max = " + fmt(spec.f_max) +
        ", components = " + std::to_string(spec.components) + ")");
  }
  const JonswapSpectrum spectrum(spec.hs, spec.tp, spec.gamma);
  const double fp = 1.0 / spec.tp;
  const double f0 = spec.f_min * fp, f1 = spec.f_max * fp;
  const auto n = static_cast<std::size_t>(spec.components);
  df_ = (f1 - f0) / static_cast<double>(n);
  std::mt19937_64 rng(spec.seed);
  for (std::size_t i = 0; i < n; ++i) {
    const double f = f0 + (static_cast<double>(i) + 0.5) * df_;
    freq_.push_back(f);
    amp_.push_back(std::sqrt(2.0 * spectrum.density(f) * df_));
    // Uniform phase from the raw 64-bit draw (std::uniform_real_distribution is not specified
    // bit for bit across standard libraries; this is).
    const double u = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
    phase_.push_back(2.0 * kPi * u);
    k_.push_back(hydro::wave_number(2.0 * kPi * f, depth, g));
  }
}

double JonswapSea::m0() const {
  double m = 0.0;
  for (double a : amp_)
    m += 0.5 * a * a;
  return m;
}

double JonswapSea::eta(double x, double t) const {
  double e = 0.0;
  for (std::size_t i = 0; i < amp_.size(); ++i)
    e += amp_[i] * std::cos(k_[i] * (x - x_paddle_) - 2.0 * kPi * freq_[i] * t - phase_[i]);
  return e;
}

IrregularPistonWavemaker::IrregularPistonWavemaker(JonswapSea sea, double ramp_time)
    : sea_(std::move(sea)), ramp_time_(ramp_time) {
  if (!(ramp_time >= 0.0)) {
    throw std::invalid_argument("IrregularPistonWavemaker: ramp_time must be >= 0 (got " +
                                fmt(ramp_time) + " s)");
  }
  x_amp_.reserve(sea_.size());
  for (std::size_t i = 0; i < sea_.size(); ++i)
    x_amp_.push_back(sea_.amplitude(i) /
                     biesel_piston_transfer(sea_.wave_number(i) * sea_.depth()));
}

double IrregularPistonWavemaker::displacement(double t) const {
  const double r = half_cosine_ramp(t, ramp_time_);
  double x = 0.0;
  for (std::size_t i = 0; i < x_amp_.size(); ++i)
    x += x_amp_[i] * std::sin(2.0 * kPi * sea_.frequency(i) * t + sea_.phase(i));
  return r * x;
}

double IrregularPistonWavemaker::velocity(double t) const {
  const double r = half_cosine_ramp(t, ramp_time_);
  const double dr = half_cosine_ramp_rate(t, ramp_time_);
  double x = 0.0, v = 0.0;
  for (std::size_t i = 0; i < x_amp_.size(); ++i) {
    const double w = 2.0 * kPi * sea_.frequency(i);
    x += x_amp_[i] * std::sin(w * t + sea_.phase(i));
    v += x_amp_[i] * w * std::cos(w * t + sea_.phase(i));
  }
  return dr * x + r * v;
}

double IrregularPistonWavemaker::target_elevation(double x, double t) const {
  return half_cosine_ramp(t, ramp_time_) * sea_.eta(x, t);
}

}  // namespace kelp::hydro
