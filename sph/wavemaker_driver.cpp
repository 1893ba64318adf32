// Piston wavemaker driver: rigid x-translation of the paddle group, motion and force record.
#include "sph/wavemaker_driver.hpp"

#include <cstdio>
#include <stdexcept>

namespace kelp::sph {

template <int D>
PistonWavemakerDriver<D>::PistonWavemakerDriver(int group,
                                                std::shared_ptr<const hydro::PaddleMotion> motion,
                                                Real record_interval)
    : group_(group), motion_(std::move(motion)), interval_(record_interval) {
  if (!motion_)
    throw std::invalid_argument("PistonWavemakerDriver: null paddle motion");
  if (!(record_interval >= 0)) {
    throw std::invalid_argument("PistonWavemakerDriver: record_interval must be >= 0 s (got " +
                                std::to_string(record_interval) + ")");
  }
}

template <int D>
void PistonWavemakerDriver<D>::move_to(Real t, const Rates<D>& latest, ParticleSet<D>& p) {
  const Real x = motion_->displacement(t);
  const Real v = motion_->velocity(t);
  const bool sample = first_call_ || t >= next_sample_ - 1e-12 * interval_;
  Vec<D> force = Vec<D>::Zero();
  const bool have_rates = latest.acc.size() == p.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::MovingBoundary || p.group[i] != group_)
      continue;
    if (sample && have_rates)
      force += p.mass[i] * latest.acc[i];  // slots are unchanged since that evaluation
    p.pos[i] = p.pos0[i];
    p.pos[i][0] += x;
    p.vel[i] = Vec<D>::Zero();
    p.vel[i][0] = v;
  }
  if (sample) {
    PaddleSample<D> s;
    s.t = t;
    s.displacement = x;
    s.velocity = v;
    s.force = force;
    s.force_time = first_call_ ? Real(0) : last_call_;
    record_.push_back(s);
    while (interval_ > 0 && next_sample_ <= t + 1e-12 * interval_)
      next_sample_ += interval_;
  }
  first_call_ = false;
  last_call_ = t;
}

template <int D>
void PistonWavemakerDriver<D>::write_csv(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f)
    throw std::runtime_error("PistonWavemakerDriver: cannot write " + path);
  // World axes: a 2D flume lies in x-z and its force is per metre of width.
  std::fprintf(f, "%s\n",
               D == 3 ? "time_s,X_m,velocity_m_s,force_time_s,force_x_N,force_y_N,force_z_N"
                      : "time_s,X_m,velocity_m_s,force_time_s,force_x_N_per_m,force_z_N_per_m");
  for (const auto& s : record_) {
    std::fprintf(f, "%.9g,%.9g,%.9g,%.9g", s.t, s.displacement, s.velocity, s.force_time);
    for (int a = 0; a < D; ++a)
      std::fprintf(f, ",%.9g", s.force[a]);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

template class PistonWavemakerDriver<2>;
template class PistonWavemakerDriver<3>;

}  // namespace kelp::sph
