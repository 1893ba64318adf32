// A run's gauge CSVs (app/gauge_recorder.hpp).
#include "app/gauge_recorder.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace kelp::app {

template <int D>
std::vector<std::string> GaugeRecorder<D>::columns(sph::GaugeQuantity q) {
  switch (q) {
    case sph::GaugeQuantity::Velocity:
      if (D == 2)
        return {"time_s", "vx_m_s", "vz_m_s"};
      return {"time_s", "vx_m_s", "vy_m_s", "vz_m_s"};
    case sph::GaugeQuantity::Pressure:
      return {"time_s", "p_Pa"};
    case sph::GaugeQuantity::Elevation:
      return {"time_s", "surface_z_m"};
  }
  return {};
}

namespace {
// Due at time t: never sampled, interval 0, or t has reached the next multiple of the interval
// after the last sample (a relative 1e-9 slack absorbs round-off of summed step times).
bool sample_due(sph::Real last, sph::Real interval, sph::Real t) {
  if (std::isnan(last) || interval <= 0)
    return true;
  const sph::Real next = (std::floor(last / interval + 1e-9) + 1.0) * interval;
  return t >= next - 1e-9 * interval;
}
}  // namespace

template <int D>
GaugeRecorder<D>::GaugeRecorder(const std::string& dir, std::vector<sph::GaugeSpec<D>> gauges,
                                const sph::FluidModel<D>& model, const sph::Domain<D>& domain,
                                const StateReader* resume, const std::string& prefix,
                                std::vector<NestingRecordPlan> records)
    : gauges_(std::move(gauges)), sampler_(model, domain), records_(std::move(records)) {
  for (std::size_t g = 0; g < gauges_.size(); ++g) {
    for (std::size_t h = 0; h < g; ++h) {
      if (gauges_[h].name == gauges_[g].name)
        throw std::invalid_argument("gauge name '" + gauges_[g].name + "' is used twice");
    }
  }
  std::vector<std::int64_t> bytes;
  if (resume) {
    last_ = resume->reals(prefix + "/last", gauges_.size());
    bytes = resume->integers(prefix + "/csv_bytes", gauges_.size());
  } else {
    last_.assign(gauges_.size(), std::numeric_limits<sph::Real>::quiet_NaN());
  }
  for (std::size_t g = 0; g < gauges_.size(); ++g) {
    const std::string path =
        (std::filesystem::path(dir) / ("gauge_" + gauges_[g].name + ".csv")).string();
    const std::vector<std::string> header = columns(gauges_[g].quantity);
    files_.push_back(resume
                         ? std::make_unique<io::CsvTable>(
                               path, header, 0, io::AppendAt{static_cast<std::uintmax_t>(bytes[g])})
                         : std::make_unique<io::CsvTable>(path, header));
  }
  std::vector<std::int64_t> samples;
  if (resume && !records_.empty()) {
    record_last_ = resume->reals(prefix + "/record_last", records_.size());
    samples = resume->integers(prefix + "/record_samples", records_.size());
  } else {
    record_last_.assign(records_.size(), std::numeric_limits<sph::Real>::quiet_NaN());
  }
  for (std::size_t r = 0; r < records_.size(); ++r) {
    const NestingRecordPlan& plan = records_[r];
    record_files_.push_back(
        resume ? std::make_unique<io::NestingRecordWriter>(
                     dir, plan.name, plan.info, io::ResumePoint{static_cast<long>(samples[r]), {}})
               : std::make_unique<io::NestingRecordWriter>(dir, plan.name, plan.info));
  }
}

template <int D>
void GaugeRecorder<D>::save_state(StateWriter& w, const std::string& prefix) const {
  std::vector<std::int64_t> bytes;
  for (const auto& f : files_)
    bytes.push_back(static_cast<std::int64_t>(f->bytes()));
  w.reals(prefix + "/last", std::vector<double>(last_.begin(), last_.end()));
  w.integers(prefix + "/csv_bytes", bytes);
  if (!records_.empty()) {
    std::vector<std::int64_t> samples;
    for (const auto& f : record_files_)
      samples.push_back(f->samples());
    w.reals(prefix + "/record_last", std::vector<double>(record_last_.begin(), record_last_.end()));
    w.integers(prefix + "/record_samples", samples);
  }
}

template <int D>
void GaugeRecorder<D>::sample_record(std::size_t r, sph::Real t) {
  const io::NestingRecordInfo& info = records_[r].info;
  const std::size_t nx = info.x.size(), nz = info.z.size();
  std::vector<double> surface(nx), u(nx * nz), w(nx * nz);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < nx; ++i) {
    sph::Vec<D> point = sph::Vec<D>::Zero();
    point[0] = static_cast<sph::Real>(info.x[i]);
    if constexpr (D == 3)
      point[1] = static_cast<sph::Real>(info.y);
    point[D - 1] = static_cast<sph::Real>(info.bed);
    const double top = sampler_.elevation(point) - info.bed;
    surface[i] = top;
    for (std::size_t j = 0; j < nz; ++j) {
      const std::size_t k = i * nz + j;
      if (!(info.z[j] <= top)) {
        u[k] = w[k] = nan;
        continue;
      }
      point[D - 1] = static_cast<sph::Real>(info.bed + info.z[j]);
      const sph::Vec<D> v = sampler_.velocity(point);
      u[k] = v[0];
      w[k] = v[D - 1];
    }
  }
  record_files_[r]->write_sample(t, surface, u, w);
  record_last_[r] = t;
}

template <int D>
void GaugeRecorder<D>::close(const std::string& status) {
  for (auto& f : record_files_) {
    f->set_status(status);
    f->close();
  }
}

template <int D>
void GaugeRecorder<D>::bind_once(bool& bound, const sph::ParticleSet<D>& p) {
  if (!bound) {
    sampler_.bind(p);
    bound = true;
  }
}

template <int D>
void GaugeRecorder<D>::sample(std::size_t g, sph::Real t) {
  const sph::GaugeSpec<D>& spec = gauges_[g];
  std::vector<double> row = {t};
  switch (spec.quantity) {
    case sph::GaugeQuantity::Velocity: {
      const sph::Vec<D> v = sampler_.velocity(spec.point);
      for (int k = 0; k < D; ++k)
        row.push_back(v[k]);
      break;
    }
    case sph::GaugeQuantity::Pressure:
      row.push_back(sampler_.pressure(spec.point));
      break;
    case sph::GaugeQuantity::Elevation:
      row.push_back(sampler_.elevation(spec.point));
      break;
  }
  files_[g]->row(row);
  files_[g]->flush();
  last_[g] = t;
}

template <int D>
void GaugeRecorder<D>::record(sph::Real t, const sph::ParticleSet<D>& p) {
  bool bound = false;
  for (std::size_t g = 0; g < gauges_.size(); ++g) {
    if (!sample_due(last_[g], gauges_[g].interval, t))
      continue;
    bind_once(bound, p);
    sample(g, t);
  }
  for (std::size_t r = 0; r < records_.size(); ++r) {
    if (!sample_due(record_last_[r], static_cast<sph::Real>(records_[r].interval), t))
      continue;
    bind_once(bound, p);
    sample_record(r, t);
  }
}

template class GaugeRecorder<2>;
template class GaugeRecorder<3>;

}  // namespace kelp::app
