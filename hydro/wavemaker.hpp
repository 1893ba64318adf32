// Piston wavemaker theory: the paddle motion that generates a target wave in a flume.
// Regular waves to first order (Biesel transfer function) or second order (the super-harmonic
// paddle term that cancels the spurious free second harmonic: the complete theory with the
// evanescent modes, Schaffer 1996, or its long-wave limit, Madsen 1971), irregular waves
// from a JONSWAP spectrum (first order, seeded and reproducible), a half-cosine ramp-up, and
// validity warnings (Ursell number, Miche breaking limit). Frame as in wave_theory.hpp: bed at
// z = 0, still water level z = h, waves travel along +x away from the paddle.
#pragma once

#include <cmath>
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include "common/option_words.hpp"
#include "hydro/wave_theory.hpp"

namespace kelp::hydro {

// Ursell number HL^2/h^3 from which second-order Stokes theory is no longer valid: 8 pi^2/3
// ~ 26.3, where the second harmonic's amplitude reaches a quarter of the first one's in
// shallow water (eta2/a = 3 Ur / (32 pi^2) as kh -> 0).
constexpr double kUrsellSecondOrderLimit =
    8.0 * 3.14159265358979323846 * 3.14159265358979323846 / 3.0;
// Miche (1944) breaking limit H/L = kMicheSteepness tanh(kh).
constexpr double kMicheSteepness = 0.142;

// Biesel (1951) piston transfer function H/S0 = 2 sinh^2(kh) / (sinh kh cosh kh + kh):
// wave height over the paddle stroke S0 (peak to peak). Tends to kh in shallow water and 2 in
// deep water. Throws std::invalid_argument for kh <= 0.
double biesel_piston_transfer(double kh);

// Amplitude [m] of the second-harmonic paddle term of Madsen (1971) for a piston generating a
// second-order Stokes wave of height H, wave number k in depth h:
//   X2 = H^2 / (32 h) (3 cosh kh / sinh^3 kh - 2 / m1),  m1 = biesel_piston_transfer(kh),
// to be added as + X2 sin(2 omega t) to X1 = (S0/2) sin(omega t). Positive for kh < ~2.8
// (the bound second harmonic needs the paddle to push more at the crest phase).
double madsen_piston_second_order(double height, double k, double depth);

// The complete second-order theory of a piston generating a regular wave (Schaffer 1996's
// super-harmonic theory for one frequency; docs/WAVES.md): the first-order field of the paddle
// (the progressive mode and the evanescent modes of linear wavemaker theory) forces, through
// the free-surface conditions and the paddle's displacement, a second-order field at 2 omega:
// bound parts for every pair of first-order modes, plus free modes that satisfy the paddle
// condition. Of those, the progressive one is the spurious free second harmonic (wave number
// k2, 4 omega^2 = g k2 tanh k2h), which the paddle term X2 cancels. Madsen's term keeps only
// the progressive mode's long-wave part: equal as kh -> 0, 2.9 times smaller at the reference
// wave's kh = 0.96.
struct SecondOrderPistonTheory {
  // Paddle term X2(t) = sin_amplitude sin(2 omega t) + cos_amplitude cos(2 omega t) [m], to add
  // to X1 = (S0/2) sin(omega t).
  double sin_amplitude = 0.0, cos_amplitude = 0.0;
  // The free second harmonic a first-order paddle (X2 = 0) radiates: elevation
  // Re(free_wave exp(i (2 omega t - k2 (x - x_paddle)))) [m], so |free_wave| is its amplitude.
  std::complex<double> free_wave;
  double k2 = 0.0;  // its wave number [1/m]
  double amplitude() const { return std::hypot(sin_amplitude, cos_amplitude); }
};
// Number of evanescent modes of the first-order field the sums run over, and a Richardson
// extrapolation from half as many: the truncation error falls as 1/N (0.14 % at N = 200 for
// the reference wave without the extrapolation; 1e-5 with it).
constexpr int kSecondOrderEvanescentModes = 256;
// Throws std::invalid_argument for height, period or depth <= 0.
SecondOrderPistonTheory complete_piston_second_order(
    double height, double period, double depth, double g = kStandardGravity,
    int evanescent_modes = kSecondOrderEvanescentModes);

// Half-cosine ramp r(t) = (1 - cos(pi t / t_ramp)) / 2 for 0 <= t < t_ramp, 1 after, 0 before;
// its derivative r'(t). t_ramp = 0 disables the ramp (r = 1 for t >= 0).
double half_cosine_ramp(double t, double t_ramp);
double half_cosine_ramp_rate(double t, double t_ramp);

// Warnings for a regular wave outside the validity of the theory used to generate it: Ursell
// number >= kUrsellSecondOrderLimit (beyond second order), steepness beyond the Miche limit
// (the wave breaks). Empty when the wave is within both.
std::vector<std::string> wave_validity_warnings(double height, double period, double depth,
                                                double g = kStandardGravity);

// Any paddle motion: horizontal displacement X(t) of the paddle from its rest position [m]
// and its velocity [m/s]. X(0) = 0, X'(0) = 0 with the ramp.
class PaddleMotion {
 public:
  virtual ~PaddleMotion() = default;
  virtual double displacement(double t) const = 0;
  virtual double velocity(double t) const = 0;
  // The free-surface elevation above still water [m] this motion is designed to generate at
  // position x (world x along the flume, the paddle at rest at x_paddle) and time t, ramped as
  // the motion is: what active absorption compares the measured elevation with.
  virtual double target_elevation(double x, double t) const = 0;
};

enum class WaveOrder { First, Second };
const char* to_string(WaveOrder order);
// The second-order paddle term's theory (WaveOrder::Second): complete_piston_second_order or
// madsen_piston_second_order.
enum class SecondOrderTheory { Complete, Madsen };
constexpr std::array<OptionWord<SecondOrderTheory>, 2> option_words(SecondOrderTheory) {
  return {{{SecondOrderTheory::Complete, "complete"}, {SecondOrderTheory::Madsen, "madsen"}}};
}

// Regular waves from a piston at rest position x_paddle:
//   X(t) = r(t) (S0/2) sin(omega t) + r(t)^2 X2(t)   (X2 only for WaveOrder::Second)
// with X2(t) = X2s sin(2 omega t) + X2c cos(2 omega t) from the chosen theory (Madsen: X2c = 0)
// with r the half-cosine ramp over ramp_periods periods (the second-order term scales with the
// square of the first-order amplitude, hence r^2). The generated wave is target() =
// StokesWave(H, T, h, g, x_paddle): eta = a cos(k (x - x_paddle) - omega t) + ...
class RegularPistonWavemaker : public PaddleMotion {
 public:
  RegularPistonWavemaker(double height, double period, double depth, WaveOrder order,
                         double ramp_periods = 2.0, double g = kStandardGravity,
                         double x_paddle = 0.0,
                         SecondOrderTheory theory = SecondOrderTheory::Complete);

  double displacement(double t) const override;
  double velocity(double t) const override;
  // r(t) a cos(theta) (+ r(t)^2 times the bound 2nd harmonic for WaveOrder::Second).
  double target_elevation(double x, double t) const override;

  const StokesWave& target() const { return wave_; }
  WaveOrder order() const { return order_; }
  double transfer() const { return transfer_; }  // Biesel H/S0 [-]
  double stroke() const { return stroke_; }      // S0 = H / transfer [m], peak to peak
  SecondOrderTheory second_order_theory() const { return theory_; }
  // X2 = sqrt(X2s^2 + X2c^2) [m] (0 for first order) and its two parts.
  double second_order_amplitude() const { return std::hypot(x2s_, x2c_); }
  double second_order_sin_amplitude() const { return x2s_; }
  double second_order_cos_amplitude() const { return x2c_; }
  double ramp_time() const { return ramp_time_; }  // [s]
  // Largest |X(t)| over a steady period [m] (the paddle's excursion after the ramp).
  double max_excursion() const;
  std::vector<std::string> warnings() const;

 private:
  StokesWave wave_;
  WaveOrder order_;
  SecondOrderTheory theory_;
  double g_, ramp_time_ = 0, transfer_ = 0, stroke_ = 0, x2s_ = 0, x2c_ = 0;
  double second_order_term(double t) const;       // X2(t) without the ramp [m]
  double second_order_term_rate(double t) const;  // dX2/dt without the ramp [m/s]
};

// JONSWAP spectrum (Hasselmann et al. 1973) as a peak-enhanced Pierson-Moskowitz spectrum:
//   S(f) = C(gamma) (5/16) Hs^2 fp^4 f^-5 exp(-1.25 (fp/f)^4) gamma^exp(-(f/fp - 1)^2/(2 sigma^2)),
//   sigma = 0.07 for f <= fp, 0.09 above,
// with C(gamma) computed by quadrature so that Hs = 4 sqrt(m0) holds exactly (C(1) = 1: the
// Pierson-Moskowitz spectrum; DNV-RP-C205's approximation is C ~ 1 - 0.287 ln gamma).
class JonswapSpectrum {
 public:
  // hs: significant wave height Hm0 [m]; tp: peak period [s]; gamma in [1, 20].
  JonswapSpectrum(double hs, double tp, double gamma);
  double density(double f) const;              // [m^2/Hz]
  double normalisation() const { return c_; }  // C(gamma) [-]

 private:
  double shape(double f) const;  // S(f) / C
  double hs_, tp_, gamma_, c_ = 1.0;
};

struct JonswapSpec {
  double hs = 0.09;        // significant wave height Hm0 [m]
  double tp = 1.4;         // peak period [s]
  double gamma = 3.3;      // peak enhancement factor [-] (3.3: mean JONSWAP)
  double f_min = 0.5;      // lowest component frequency, in units of fp [-]
  double f_max = 3.0;      // highest component frequency, in units of fp [-]
  int components = 200;    // number of components, equispaced in f
  std::uint64_t seed = 1;  // std::mt19937_64 seed of the random phases
};

// Irregular long-crested sea (JonswapSpectrum of spec) as a sum of linear components
// a_i cos(k_i (x - x_paddle) -
// omega_i t - phi_i), a_i = sqrt(2 S(f_i) df) at the midpoints f_i of equal bands df over
// [f_min fp, f_max fp], phases phi_i uniform in [0, 2 pi) from std::mt19937_64(seed) (the
// same seed gives the same sea on every platform). The record repeats after 1/df.
class JonswapSea {
 public:
  JonswapSea(const JonswapSpec& spec, double depth, double g = kStandardGravity,
             double x_paddle = 0.0);

  const JonswapSpec& spec() const { return spec_; }
  std::size_t size() const { return amp_.size(); }
  double frequency(std::size_t i) const { return freq_[i]; }  // [Hz]
  double amplitude(std::size_t i) const { return amp_[i]; }   // [m]
  double phase(std::size_t i) const { return phase_[i]; }     // [rad]
  double wave_number(std::size_t i) const { return k_[i]; }   // [1/m]
  double df() const { return df_; }                           // [Hz]
  double depth() const { return depth_; }                     // [m]
  double x_reference() const { return x_paddle_; }            // [m] x of theta's origin
  // Zeroth moment of the discrete sea, sum a_i^2 / 2 [m^2]; Hm0 = 4 sqrt(m0).
  double m0() const;
  double eta(double x, double t) const;  // [m]

 private:
  JonswapSpec spec_;
  double depth_, x_paddle_, df_;
  std::vector<double> freq_, amp_, phase_, k_;
};

// First-order piston motion for a JonswapSea: each component by its own Biesel transfer,
//   X(t) = r(t) sum_i (a_i / m1(k_i h)) sin(omega_i t + phi_i),
// ramped over ramp_time seconds.
class IrregularPistonWavemaker : public PaddleMotion {
 public:
  IrregularPistonWavemaker(JonswapSea sea, double ramp_time);

  double displacement(double t) const override;
  double velocity(double t) const override;
  double target_elevation(double x, double t) const override;  // r(t) sea().eta(x, t)
  const JonswapSea& sea() const { return sea_; }
  double ramp_time() const { return ramp_time_; }

 private:
  JonswapSea sea_;
  double ramp_time_;
  std::vector<double> x_amp_;  // a_i / m1_i
};

}  // namespace kelp::hydro
