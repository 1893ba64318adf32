// Analysis of measured wave records (gauge time series): zero-up-crossing statistics,
// harmonic amplitudes by least squares, and the incident/reflected separation of Goda &
// Suzuki (1976) from two gauges. Used by the flume tests, the flume benchmark and
// post-processing; the theory they compare with is in wave_theory.hpp.
#pragma once

#include <complex>
#include <vector>

namespace kelp::hydro {

// Zero-up-crossing statistics of a record eta(t) (mean removed first) over [t0, t1]: the
// waves between successive up-crossings (crossing times by linear interpolation).
struct CrossingStats {
  int waves = 0;             // complete waves found
  double period = 0;         // mean zero-up-crossing period [s]
  double height = 0;         // mean wave height (max - min per wave) [m]
  double crest = 0;          // mean crest (max per wave, above the record mean) [m]
  double trough = 0;         // mean trough (min per wave, below the record mean; negative) [m]
  double mean = 0;           // record mean over [t0, t1] [m]
  double height_spread = 0;  // (max - min) / mean of the individual heights [-]
};
CrossingStats zero_crossing_stats(const std::vector<double>& t, const std::vector<double>& eta,
                                  double t0, double t1);

// Least-squares fit of y(t) = c0 + sum_{n=1..harmonics} (A_n cos(n omega t) + B_n sin(n omega t))
// over the samples with t in [t0, t1]; returns Z_n = A_n + i B_n for n = 0..harmonics (Z_0 = c0),
// so that the n-th harmonic is Re(Z_n exp(-i n omega t)) with amplitude |Z_n|.
std::vector<std::complex<double>> harmonic_fit(const std::vector<double>& t,
                                               const std::vector<double>& y, double omega,
                                               int harmonics, double t0, double t1);

// A measured record against a target record at the same sample times, over [t0, t1]: the first
// two harmonics of both by harmonic_fit. phase1 is arg(Z1 measured / Z1 target) in degrees
// (positive: the measured wave lags the target, its crest passes later); mean_drift the
// measured record's mean over the last period of the window minus that over the first.
struct HarmonicComparison {
  double amplitude1 = 0, target1 = 0;  // |Z1| measured, target
  double phase1_deg = 0;               // arg(Z1 / Z1_target) [deg]
  double amplitude2 = 0, target2 = 0;  // |Z2| measured, target
  double mean = 0;                     // measured mean over [t0, t1]
  double mean_drift = 0;               // mean(last period) - mean(first period)
  double amplitude1_error() const { return amplitude1 / target1 - 1.0; }
};
HarmonicComparison compare_harmonics(const std::vector<double>& t, const std::vector<double>& y,
                                     const std::vector<double>& target, double omega, double t0,
                                     double t1);

// Goda & Suzuki (1976): first-harmonic complex amplitudes Z1, Z2 (as from harmonic_fit) at
// gauges x1 and x2 of a wave of number k give the incident and reflected amplitudes,
// Z(x) = I exp(i k x) + R exp(-i k x). Ill-conditioned when k |x2 - x1| is near a multiple of
// pi (Goda & Suzuki's rule: 0.05 < |x2 - x1| / L < 0.45); throws std::invalid_argument there.
struct ReflectionSplit {
  double incident = 0;                                         // |I| [m]
  double reflected = 0;                                        // |R| [m]
  std::complex<double> incident_z, reflected_z;                // I, R [m]
  double coefficient() const { return reflected / incident; }  // Kr
};
ReflectionSplit goda_suzuki(std::complex<double> z1, double x1, std::complex<double> z2, double x2,
                            double k);

}  // namespace kelp::hydro
