// Gauges: the fluid particles of a set handed to a FieldSampler (velocity, pressure, fluid
// fraction, free surface), and the CSV recorder.
#include "sph/gauges.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

namespace kelp::sph {

namespace {

std::string format_value(Real v) {
  if (std::isnan(v))
    return "nan";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace

const char* to_string(GaugeQuantity q) {
  switch (q) {
    case GaugeQuantity::Velocity:
      return "velocity";
    case GaugeQuantity::Pressure:
      return "pressure";
    case GaugeQuantity::Elevation:
      return "elevation";
  }
  return "?";
}

std::optional<GaugeQuantity> gauge_quantity_from_word(const std::string& word) {
  for (GaugeQuantity q :
       {GaugeQuantity::Velocity, GaugeQuantity::Pressure, GaugeQuantity::Elevation}) {
    if (word == to_string(q))
      return q;
  }
  return std::nullopt;
}

// --- sampler -------------------------------------------------------------------------------

template <int D>
GaugeSampler<D>::GaugeSampler(const FluidModel<D>& model, const Domain<D>& domain)
    : model_(model), field_(model.kernel, model.opt.dp, domain) {}

template <int D>
void GaugeSampler<D>::bind(const ParticleSet<D>& p) {
  std::vector<Vec<D>> pos, vel;
  std::vector<Real> vol, press;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i]))
      continue;
    pos.push_back(p.pos[i]);
    vel.push_back(p.vel[i]);
    vol.push_back(p.mass[i] / p.rho[i]);
    press.push_back(model_.eos.pressure(p.rho[i]));
  }
  field_.bind(std::move(pos), std::move(vel), std::move(vol), std::move(press));
  p_ = &p;
}

template <int D>
const FieldSampler<D>& GaugeSampler<D>::field() const {
  if (p_ == nullptr)
    throw std::logic_error("GaugeSampler: bind() a particle set before sampling");
  return field_;
}

template <int D>
Real GaugeSampler<D>::fluid_fraction(const Vec<D>& x) const {
  return field().fluid_fraction(x);
}

template <int D>
Vec<D> GaugeSampler<D>::velocity(const Vec<D>& x) const {
  return field().velocity(x);
}

template <int D>
Real GaugeSampler<D>::pressure(const Vec<D>& x) const {
  return field().pressure(x);
}

template <int D>
Real GaugeSampler<D>::elevation(const Vec<D>& x) const {
  return field().elevation(x);
}

// --- recorder ------------------------------------------------------------------------------

template <int D>
std::string GaugeRecorder<D>::header(GaugeQuantity q) {
  switch (q) {
    case GaugeQuantity::Velocity:
      return D == 2 ? "time_s,vx_m_s,vz_m_s" : "time_s,vx_m_s,vy_m_s,vz_m_s";
    case GaugeQuantity::Pressure:
      return "time_s,p_Pa";
    case GaugeQuantity::Elevation:
      return "time_s,surface_z_m";
  }
  return "";
}

template <int D>
GaugeRecorder<D>::GaugeRecorder(const std::string& dir, std::vector<GaugeSpec<D>> gauges,
                                const FluidModel<D>& model, const Domain<D>& domain)
    : gauges_(std::move(gauges)), sampler_(model, domain) {
  for (std::size_t g = 0; g < gauges_.size(); ++g) {
    for (std::size_t h = 0; h < g; ++h) {
      if (gauges_[h].name == gauges_[g].name)
        throw std::invalid_argument("gauge name '" + gauges_[g].name + "' is used twice");
    }
  }
  for (const GaugeSpec<D>& g : gauges_) {
    const std::string path = (std::filesystem::path(dir) / ("gauge_" + g.name + ".csv")).string();
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
      const std::string why = std::strerror(errno);
      for (std::FILE* open : files_)
        std::fclose(open);
      files_.clear();
      throw GaugeOutputError("cannot open '" + path + "': " + why);
    }
    files_.push_back(f);
    paths_.push_back(path);
    last_.push_back(std::numeric_limits<Real>::quiet_NaN());
    const std::string head = header(g.quantity) + "\n";
    if (std::fputs(head.c_str(), f) < 0 || std::fflush(f) != 0)
      throw GaugeOutputError("cannot write '" + path + "': " + std::strerror(errno));
  }
}

template <int D>
GaugeRecorder<D>::~GaugeRecorder() {
  for (std::FILE* f : files_)
    std::fclose(f);
}

template <int D>
void GaugeRecorder<D>::sample(std::size_t g, Real t) {
  const GaugeSpec<D>& spec = gauges_[g];
  std::string row = format_value(t);
  switch (spec.quantity) {
    case GaugeQuantity::Velocity: {
      const Vec<D> v = sampler_.velocity(spec.point);
      for (int k = 0; k < D; ++k)
        row += "," + format_value(v[k]);
      break;
    }
    case GaugeQuantity::Pressure:
      row += "," + format_value(sampler_.pressure(spec.point));
      break;
    case GaugeQuantity::Elevation:
      row += "," + format_value(sampler_.elevation(spec.point));
      break;
  }
  row += '\n';
  if (std::fputs(row.c_str(), files_[g]) < 0 || std::fflush(files_[g]) != 0)
    throw GaugeOutputError("cannot write '" + paths_[g] + "': " + std::strerror(errno));
  last_[g] = t;
}

template <int D>
void GaugeRecorder<D>::record(Real t, const ParticleSet<D>& p) {
  bool bound = false;
  for (std::size_t g = 0; g < gauges_.size(); ++g) {
    // Due: never sampled, interval 0, or t has reached the next multiple of the interval
    // after the last sample (a relative 1e-9 slack absorbs round-off of summed step times).
    const Real interval = gauges_[g].interval;
    bool due = std::isnan(last_[g]) || interval <= 0;
    if (!due) {
      const Real next = (std::floor(last_[g] / interval + 1e-9) + 1.0) * interval;
      due = t >= next - 1e-9 * interval;
    }
    if (!due)
      continue;
    if (!bound) {
      sampler_.bind(p);
      bound = true;
    }
    sample(g, t);
  }
}

template <int D>
void GaugeRecorder<D>::record_all(Real t, const ParticleSet<D>& p) {
  if (gauges_.empty())
    return;
  sampler_.bind(p);
  for (std::size_t g = 0; g < gauges_.size(); ++g)
    sample(g, t);
}

template class GaugeSampler<2>;
template class GaugeSampler<3>;
template class GaugeRecorder<2>;
template class GaugeRecorder<3>;

}  // namespace kelp::sph
