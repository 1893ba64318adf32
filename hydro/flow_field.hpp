// Prescribed flow fields for the reduced-order (Morison) hydrodynamics: the fluid velocity and
// its local acceleration anywhere in the water column, and the free surface. Coordinates are
// kelp's world frame: gravity along -z, the bed at z = 0, the still water level at z = depth().
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/option_words.hpp"
#include "hydro/wave_theory.hpp"

namespace kelp::hydro {

class FlowField {
 public:
  virtual ~FlowField() = default;
  // Fluid velocity at world point x, time t [m/s].
  virtual Eigen::Vector3d velocity(const Eigen::Vector3d& x, double t) const = 0;
  // Local acceleration du/dt at a fixed point [m/s^2] (the convective part is neglected by the
  // Morison load: it is second order in the wave steepness).
  virtual Eigen::Vector3d acceleration(const Eigen::Vector3d& x, double t) const = 0;
  // Free-surface elevation above the still water level at (x, y) [m].
  virtual double surface_elevation(double x, double y, double t) const = 0;
  // Still water depth h [m]: the still water level is at z = h.
  virtual double depth() const = 0;
  // Amplitude [m/s] and period [s] of the oscillatory part of the horizontal velocity at height
  // z, for the Keulegan–Carpenter number KC = amplitude * period / D; period 0: steady flow.
  virtual double oscillation_amplitude(double z) const = 0;
  virtual double oscillation_period() const = 0;

  // World z of the free surface, h + eta [m].
  double free_surface(double x, double y, double t) const {
    return depth() + surface_elevation(x, y, t);
  }
};

// Regular second-order Stokes waves travelling along +x.
class StokesWaves : public FlowField {
 public:
  explicit StokesWaves(const StokesWave& wave) : wave_(wave) {}
  Eigen::Vector3d velocity(const Eigen::Vector3d& x, double t) const override;
  Eigen::Vector3d acceleration(const Eigen::Vector3d& x, double t) const override;
  double surface_elevation(double x, double y, double t) const override;
  double depth() const override { return wave_.depth(); }
  double oscillation_amplitude(double z) const override { return wave_.u_amplitude(z); }
  double oscillation_period() const override { return wave_.period(); }
  const StokesWave& wave() const { return wave_; }

 private:
  StokesWave wave_;
};

// Horizontal current U(t) f(z) along a fixed horizontal direction, with
// U(t) = speed + amplitude sin(2 pi t / period + phase) (period 0: steady, amplitude unused)
// and the depth profile f(z) = 1 (uniform) or (z / h)^exponent (power law, 0 <= z <= h).
struct CurrentParams {
  enum class Profile { Uniform, Power };
  double depth = 0.0;                                    // h [m]
  double speed = 0.0;                                    // U0 [m/s]
  double amplitude = 0.0;                                // U1 [m/s]
  double period = 0.0;                                   // [s], 0 = steady
  double phase = 0.0;                                    // [rad]
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // horizontal unit vector
  Profile profile = Profile::Uniform;
  double exponent = 1.0 / 7.0;  // power-law exponent [-]
};
constexpr std::array<OptionWord<CurrentParams::Profile>, 2> option_words(CurrentParams::Profile) {
  return {{{CurrentParams::Profile::Uniform, "uniform"}, {CurrentParams::Profile::Power, "power"}}};
}

class UniformCurrent : public FlowField {
 public:
  explicit UniformCurrent(const CurrentParams& p);
  Eigen::Vector3d velocity(const Eigen::Vector3d& x, double t) const override;
  Eigen::Vector3d acceleration(const Eigen::Vector3d& x, double t) const override;
  double surface_elevation(double, double, double) const override { return 0.0; }
  double depth() const override { return p_.depth; }
  double oscillation_amplitude(double z) const override;
  double oscillation_period() const override { return p_.period; }
  double profile(double z) const;  // f(z)

 private:
  CurrentParams p_;
};

// A measured velocity record: horizontal (and optionally vertical) velocity at one or several
// heights, linearly interpolated in time and height (held constant above the highest and below
// the lowest height). CSV: a header "time,u@Z1,u@Z2,...,w@Z1,..." (Z: height above the bed
// [m], at least one u column, heights increasing within u and within w), then one row per time,
// times strictly increasing. '#' starts a comment line. The horizontal velocity acts along
// `direction`. The free surface is flat at z = depth.
class MeasuredRecord : public FlowField {
 public:
  // Largest record file read (a regular file only; hydro/input_file.hpp).
  static constexpr std::size_t kMaxRecordBytes = std::size_t{256} << 20;  // 256 MiB
  // Throws std::runtime_error "FILE:LINE:COLUMN: what is wrong" on a malformed record.
  static MeasuredRecord from_file(const std::string& path, double depth,
                                  const Eigen::Vector3d& direction);
  static MeasuredRecord from_text(const std::string& text, const std::string& display_name,
                                  double depth, const Eigen::Vector3d& direction);

  Eigen::Vector3d velocity(const Eigen::Vector3d& x, double t) const override;
  Eigen::Vector3d acceleration(const Eigen::Vector3d& x, double t) const override;
  double surface_elevation(double, double, double) const override { return 0.0; }
  double depth() const override { return depth_; }
  // Half the range of u over the record at each u height, interpolated linearly in z.
  double oscillation_amplitude(double z) const override;
  // Mean zero-upcrossing period of u - mean(u) at the lowest u height; 0 if under two.
  double oscillation_period() const override { return period_; }
  double start_time() const { return time_.front(); }
  double end_time() const { return time_.back(); }

 private:
  struct Series {
    std::vector<double> heights;              // increasing
    std::vector<std::vector<double>> values;  // values[row][height]
  };
  // Value (derivative = false) or time slope (derivative = true) of a series at (z, t).
  double sample(const Series& s, double z, double t, bool derivative) const;

  double depth_ = 0.0;
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitX();
  // Fills period_ and half_range_ (computed once: the drag law asks for them often).
  void compute_oscillation();

  std::vector<double> time_;
  Series u_, w_;
  double period_ = 0.0;
  std::vector<double> half_range_;  // per u height
};

}  // namespace kelp::hydro
