// Piston wavemaker theory: Biesel transfer, Madsen (1971) second-order paddle term, ramp,
// validity warnings, JONSWAP irregular sea (peak-enhanced Pierson-Moskowitz) and its first-order
// paddle motion.
#include "hydro/wavemaker.hpp"

#include <algorithm>
#include <cmath>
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
                                               double x_paddle)
    : wave_(height, period, depth, g, x_paddle), order_(order), g_(g) {
  if (!(ramp_periods >= 0.0)) {
    throw std::invalid_argument("RegularPistonWavemaker: ramp_periods must be >= 0 (got " +
                                fmt(ramp_periods) + ")");
  }
  ramp_time_ = ramp_periods * period;
  transfer_ = biesel_piston_transfer(wave_.k() * depth);
  stroke_ = height / transfer_;
  x2_ = order == WaveOrder::Second ? madsen_piston_second_order(height, wave_.k(), depth) : 0.0;
}

double RegularPistonWavemaker::displacement(double t) const {
  const double r = half_cosine_ramp(t, ramp_time_);
  const double w = wave_.omega();
  return r * 0.5 * stroke_ * std::sin(w * t) + r * r * x2_ * std::sin(2.0 * w * t);
}

double RegularPistonWavemaker::velocity(double t) const {
  const double r = half_cosine_ramp(t, ramp_time_);
  const double dr = half_cosine_ramp_rate(t, ramp_time_);
  const double w = wave_.omega();
  const double x1 = 0.5 * stroke_;
  return dr * x1 * std::sin(w * t) + r * x1 * w * std::cos(w * t) +
         2.0 * r * dr * x2_ * std::sin(2.0 * w * t) + r * r * x2_ * 2.0 * w * std::cos(2.0 * w * t);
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
    m = std::max(m, std::abs(0.5 * stroke_ * std::sin(th) + x2_ * std::sin(2.0 * th)));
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
