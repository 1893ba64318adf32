// What a wave window follows (docs/WAVES.md, "Wave window"; "Nested windows"): the target flow
// its fluid starts from, its relaxation zones pull towards and its end pistons' volume flux
// follows. Three targets: a Stokes wave (WindowWave, sph/wave_window.hpp), a linear JONSWAP sea
// (JonswapWindowTarget, below) and a recorded field (RecordedWindowTarget, below): the free
// surface and the velocity on an x-z grid sampled by
// a coarser run (its <nesting_record>, io/nesting_record.hpp), so that a fine window nests
// one-way inside a coarse flume or window. Coordinates: x along the window (world), z up from
// the bed; the target is uniform across the window (y).
#pragma once

#include <utility>
#include <vector>

#include "common/window_record.hpp"
#include "hydro/wavemaker.hpp"

namespace kelp::hydro {
class StokesWave;
}

namespace kelp::sph {

class WindowTarget {
 public:
  virtual ~WindowTarget() = default;
  virtual double depth() const = 0;                          // still water depth h [m]
  virtual double eta(double x, double t) const = 0;          // elevation above h [m]
  virtual double u(double x, double z, double t) const = 0;  // [m/s]
  virtual double w(double x, double z, double t) const = 0;  // [m/s]
  // (u, w) at once [m/s] (the relaxation zones' call: a target may share work between them).
  virtual std::pair<double, double> velocity(double x, double z, double t) const {
    return {u(x, z, t), w(x, z, t)};
  }
  // Pressure [Pa] for the fluid's initial density and relax="velocity_density", never below 0.
  virtual double pressure(double x, double z, double t, double rho0, double g) const = 0;
  // The volume flux per unit width an end piston at x follows [m^2/s], and its time integral
  // from t = 0 [m^2]; the piston's face moves by piston_volume / h.
  virtual double piston_flux(double x, double t) const = 0;
  virtual double piston_volume(double x, double t) const = 0;
  // The lowest and highest piston_volume(x, t) / h over the target's time span [m].
  virtual std::pair<double, double> piston_travel(double x) const = 0;
  // The highest elevation within [x0, x1] over the target's time span [m] (the tank's room).
  virtual double highest_crest(double x0, double x1) const = 0;
  // Amplitude of u at (x, z) [m/s] (a coupled stem's start check).
  virtual double u_amplitude(double x, double z) const = 0;
  // The Stokes wave behind the target; nullptr for a recorded target.
  virtual const hydro::StokesWave* stokes_wave() const { return nullptr; }
};

// A JONSWAP sea (hydro::JonswapSea, its components a_i cos theta_i, theta_i = k_i (x - x0) -
// omega_i t - phi_i) to first order: the sum of the components' linear fields, evaluated at
// Wheeler's stretched height z h / (h + eta) (Wheeler 1970, J. Petrol. Technol. 22), and pistons
// that follow the linear fluxes (a_i omega_i / k_i) cos theta_i of the components up to 1.5 fp (the
// shorter ones carry their flux near the surface, where a piston's uniform motion does not
// match it; the zones impose them). The time span of the travel and the crest is one repeat
// of the sea, 1/df.
class JonswapWindowTarget : public WindowTarget {
 public:
  explicit JonswapWindowTarget(hydro::JonswapSea sea);

  double depth() const override { return sea_.depth(); }
  double eta(double x, double t) const override;
  double u(double x, double z, double t) const override;
  double w(double x, double z, double t) const override;
  // One pass over the components: each phase's sine and cosine once, cosh and sinh from one
  // exponential.
  std::pair<double, double> velocity(double x, double z, double t) const override;
  double pressure(double x, double z, double t, double rho0, double g) const override;
  double piston_flux(double x, double t) const override;
  double piston_volume(double x, double t) const override;
  std::pair<double, double> piston_travel(double x) const override;
  double highest_crest(double x0, double x1) const override;
  // sqrt(2 sum u_i^2): the significant amplitude of u at height z.
  double u_amplitude(double x, double z) const override;
  const hydro::JonswapSea& sea() const { return sea_; }

 private:
  double theta(std::size_t i, double x, double t) const;
  // Wheeler's stretched height of z under the elevation eta (window_target.cpp).
  double stretched(double z, double eta) const;
  // Times sampled over one repeat of the sea (the travel and the crest).
  std::vector<double> repeat_times() const;

  hydro::JonswapSea sea_;
  std::vector<double> omega_;          // [rad/s]
  std::vector<double> u_scale_;        // a_i omega_i / sinh(k_i h) [1/s]
  std::size_t piston_components_ = 0;  // the pistons follow components [0, this)
};

using kelp::WindowRecordSamples;

// The recorded field, interpolated linearly in t and bilinearly in (x, z) (clamped at the
// grid's edges). Above the last wet level of a column the velocity is that level's. The
// pressure is hydrostatic below the local surface, rho0 g (surface - z). The piston flux
// follows the linear flux of the Stokes window: the record's Q = integral of u from the bed to
// the still water level (trapezoids), less its mean over the record (a window closed by
// pistons passes no net transport), low-passed at `piston_cutoff` [Hz] (<= 0: 1.5 times the
// frequency of each column's largest flux component, between a regular wave's first and
// second harmonics); linear in t between samples, and piston_volume is its exact integral.
// Time t of the window is record time t + offset.
class RecordedWindowTarget : public WindowTarget {
 public:
  // Throws std::invalid_argument for fewer than 2 samples along an axis, axes not increasing,
  // array sizes that do not match or a column without water.
  RecordedWindowTarget(WindowRecordSamples samples, double offset, double piston_cutoff = 0);

  double depth() const override { return s_.depth; }
  double eta(double x, double t) const override;
  double u(double x, double z, double t) const override;
  double w(double x, double z, double t) const override;
  double pressure(double x, double z, double t, double rho0, double g) const override;
  double piston_flux(double x, double t) const override;
  double piston_volume(double x, double t) const override;
  std::pair<double, double> piston_travel(double x) const override;
  double highest_crest(double x0, double x1) const override;
  double u_amplitude(double x, double z) const override;

  // Window time span the record covers [s] (its first and last sample, less the offset).
  double first_time() const { return s_.t.front() - offset_; }
  double last_time() const { return s_.t.back() - offset_; }
  const WindowRecordSamples& samples() const { return s_; }
  double piston_cutoff() const { return cutoff_; }  // [Hz] the lowest used over the columns

 private:
  // Bracketing index and weight along an increasing axis (clamped).
  static std::pair<std::size_t, double> locate(const std::vector<double>& axis, double v);
  double column_value(const std::vector<double>& field, std::size_t n, double x, double z) const;
  double time_blend(const std::vector<double>& field, double x, double z, double t) const;

  WindowRecordSamples s_;
  double offset_;
  double cutoff_ = 0;
  std::vector<double> flux_;    // Q at each sample, nt x nx [m^2/s]
  std::vector<double> volume_;  // its integral from the first sample, nt x nx [m^2]
};

}  // namespace kelp::sph
