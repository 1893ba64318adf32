// Piston wavemaker for the SPH flume: a BoundaryDriver that moves one MovingBoundary group
// rigidly along x by a hydro::PaddleMotion (regular 1st/2nd order or JONSWAP), and records
// the paddle motion and the fluid's force on the paddle.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hydro/wavemaker.hpp"
#include "sph/simulation.hpp"

namespace kelp::sph {

template <int D>
struct PaddleSample {
  Real t = 0;             // [s]
  Real displacement = 0;  // X(t) [m]
  Real velocity = 0;      // X'(t) [m/s]
  // Fluid force on the paddle [N] (2D: N per metre of width) from the evaluation preceding
  // this call: sum of mass * acc over the group's particles (pressure and viscous terms).
  Vec<D> force = Vec<D>::Zero();
  Real force_time = 0;  // [s] time of that evaluation
};

template <int D>
class PistonWavemakerDriver : public BoundaryDriver<D> {
 public:
  // group: the MovingBoundary group of the paddle particles (their pos0 is the rest position);
  // record_interval: a sample is kept at the first call at or after each multiple of it
  // (0: every call).
  PistonWavemakerDriver(int group, std::shared_ptr<const hydro::PaddleMotion> motion,
                        Real record_interval = 0.01);

  void move_to(Real t, const Rates<D>& latest, ParticleSet<D>& p) override;

  const std::vector<PaddleSample<D>>& record() const { return record_; }
  // CSV with a header: time_s, X_m, velocity_m_s, force_time_s, then the force components:
  // 2D force_x_N_per_m, force_z_N_per_m (the x-z plane); 3D force_x_N, force_y_N, force_z_N.
  void write_csv(const std::string& path) const;
  int group() const { return group_; }
  const hydro::PaddleMotion& motion() const { return *motion_; }

 private:
  int group_;
  std::shared_ptr<const hydro::PaddleMotion> motion_;
  Real interval_;
  Real next_sample_ = 0;
  Real last_call_ = 0;
  bool first_call_ = true;
  std::vector<PaddleSample<D>> record_;
};

}  // namespace kelp::sph
