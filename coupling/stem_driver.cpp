// StemDriver: fluid force -> segment wrenches -> chain advance -> rigid particle motion.
#include "coupling/stem_driver.hpp"

#include <chrono>
#include <stdexcept>

#include <Eigen/Geometry>

namespace kelp::coupling {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

StemDriver::StemDriver(std::shared_ptr<mb::ChainSystem> chain, StemGeometry geometry,
                       std::int64_t first_id, int group, sph::TimeScheme scheme,
                       StageCoupling stages)
    : chain_(std::move(chain)),
      geometry_(std::move(geometry)),
      first_id_(first_id),
      group_(group),
      scheme_(scheme),
      stages_(stages) {
  if (!chain_)
    throw std::invalid_argument("StemDriver: null chain");
  placed_ = chain_->state();
  wrenches_.assign(chain_->model().size(), mb::Wrench{});
}

Eigen::Vector3d StemDriver::last_force() const {
  return force_sum_;
}

void StemDriver::sum_wrenches(const sph::Rates<3>& latest, const sph::ParticleSet<3>& p) {
  for (auto& w : wrenches_)
    w = mb::Wrench{};
  force_sum_.setZero();
  power_ = 0.0;
  const auto count = static_cast<std::int64_t>(geometry_.particles.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != sph::ParticleKind::MovingBoundary || p.group[i] != group_)
      continue;
    const std::int64_t local = p.id[i] - first_id_;
    if (local < 0 || local >= count)
      continue;
    const StemParticle& q = geometry_.particles[static_cast<std::size_t>(local)];
    const Eigen::Vector3d f = p.mass[i] * latest.acc[i];
    // Arm from the segment's centre in the placement the force was evaluated in (not p.pos,
    // which may be wrapped across a periodic boundary).
    const Eigen::Vector3d arm = placed_.orientation[q.segment].normalized() * q.body;
    wrenches_[q.segment].force += f;
    wrenches_[q.segment].torque += arm.cross(f);
    force_sum_ += f;
    power_ += f.dot(p.vel[i]);
  }
}

void StemDriver::place(const mb::ChainState& state, sph::ParticleSet<3>& p) const {
  const auto count = static_cast<std::int64_t>(geometry_.particles.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != sph::ParticleKind::MovingBoundary || p.group[i] != group_)
      continue;
    const std::int64_t local = p.id[i] - first_id_;
    if (local < 0 || local >= count)
      continue;
    const StemParticle& q = geometry_.particles[static_cast<std::size_t>(local)];
    p.pos[i] = world_position(state, q);
    p.vel[i] = world_velocity(state, q);
  }
}

void StemDriver::move_to(sph::Real t, const sph::Rates<3>& latest, sph::ParticleSet<3>& p) {
  const auto t_start = Clock::now();
  ++calls_;
  const bool predictor = scheme_ == sph::TimeScheme::Symplectic && (calls_ % 2 == 1);
  sum_wrenches(latest, p);

  double chain_time = 0.0;
  if (predictor && stages_ == StageCoupling::CorrectorOnly) {
    // Rigid extrapolation of every segment over t - t^n with its velocities at t^n.
    const mb::ChainState now = chain_->state();
    const double tau = t - chain_->time();
    mb::ChainState ext = now;
    for (std::size_t j = 0; j < ext.position.size(); ++j) {
      ext.position[j] += tau * now.velocity[j];
      const Eigen::Vector3d rot = tau * now.angular_velocity[j];
      const double angle = rot.norm();
      if (angle > 0.0) {
        ext.orientation[j] =
            Eigen::Quaterniond(Eigen::AngleAxisd(angle, rot / angle)) * now.orientation[j];
      }
    }
    placed_ = ext;
  } else {
    const mb::ChainState before = chain_->state();
    const double t0 = chain_->time();
    const auto t_chain = Clock::now();
    chain_->set_segment_wrenches(wrenches_);
    chain_->advance_to(t);
    const mb::ChainState after = chain_->state();
    chain_time = seconds_since(t_chain);
    chain_seconds_ += chain_time;
    const double dt = t - t0;
    // Work of the held wrenches: F . (r_new - r_old) exactly for a constant force; the torque
    // by the trapezoidal rule on omega.
    double work = 0.0;
    for (std::size_t j = 0; j < wrenches_.size(); ++j) {
      work += wrenches_[j].force.dot(after.position[j] - before.position[j]);
      work += wrenches_[j].torque.dot(0.5 * dt *
                                      (before.angular_velocity[j] + after.angular_velocity[j]));
    }
    if (added_mass_ && dt > 0.0) {
      std::vector<Eigen::Vector3d> a(after.velocity.size());
      for (std::size_t j = 0; j < a.size(); ++j)
        a[j] = (after.velocity[j] - before.velocity[j]) / dt;
      added_mass_->filter_accelerations(a, dt, added_mass_filter_time_);
    }
    impulse_ += dt * force_sum_;
    work_ += work;
    if (keep_records) {
      CouplingRecord rec;
      rec.time = t;
      rec.dt = dt;
      rec.force = force_sum_;
      const Eigen::Vector3d base = chain_->model().rod.base;
      for (std::size_t j = 0; j < wrenches_.size(); ++j) {
        rec.moment += wrenches_[j].torque + (placed_.position[j] - base).cross(wrenches_[j].force);
      }
      rec.power = power_;
      rec.work = work;
      records_.push_back(rec);
    }
    placed_ = after;
  }
  place(placed_, p);
  exchange_seconds_ += seconds_since(t_start) - chain_time;
}

}  // namespace kelp::coupling
