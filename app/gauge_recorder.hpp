// A run's gauges: samples the case's gauges (sph/gauges.hpp) at their intervals and writes
// DIR/gauge_<name>.csv, one file per gauge, header with units, through io::CsvTable:
//   velocity:  time_s,vx_m_s,vz_m_s (2D) / time_s,vx_m_s,vy_m_s,vz_m_s (3D)
//   pressure:  time_s,p_Pa
//   elevation: time_s,surface_z_m   (absolute height of the free surface)
// Each row is written whole and flushed; values print with round-trip precision, NaN as "nan".
// It also samples the case's nesting records (<nesting_record>, io/nesting_record.hpp): the
// elevation of each column and the velocity at each level below it, NaN above it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/state_archive.hpp"
#include "io/csv_table.hpp"
#include "io/nesting_record.hpp"
#include "sph/gauges.hpp"

namespace kelp::app {

// A nesting record to sample: its file's name and grid (x world, z above `info.bed`; 3D: the
// plane y = info.y) and its interval [s].
struct NestingRecordPlan {
  std::string name;
  io::NestingRecordInfo info;
  double interval = 0;
};

template <int D>
class GaugeRecorder {
 public:
  // Creates the files. Throws io::OutputError, std::invalid_argument for a name used twice.
  // `resume`: a resumed run, the sampling times and the files' lengths of its checkpoint
  // (save_state under `prefix`); the files are cut to them and continued.
  GaugeRecorder(const std::string& dir, std::vector<sph::GaugeSpec<D>> gauges,
                const sph::FluidModel<D>& model, const sph::Domain<D>& domain,
                const StateReader* resume = nullptr, const std::string& prefix = {},
                std::vector<NestingRecordPlan> records = {});

  // Checkpoint: the time of each gauge's last sample and each file's length.
  void save_state(StateWriter& w, const std::string& prefix) const;

  // Samples every gauge that is due at time t: at its first call, then at the first call at or
  // after each multiple of its interval (interval 0: every call). The row carries the actual
  // time t. Binds the sampler only when some gauge is due. Throws io::OutputError.
  void record(sph::Real t, const sph::ParticleSet<D>& p);

  // The nesting records' status ("completed" or "failed: ..."), files closed.
  void close(const std::string& status);

  const std::vector<sph::GaugeSpec<D>>& gauges() const { return gauges_; }
  static std::vector<std::string> columns(sph::GaugeQuantity q);

 private:
  void sample(std::size_t g, sph::Real t);
  void sample_record(std::size_t r, sph::Real t);
  // Binds the sampler to p once per record() call.
  void bind_once(bool& bound, const sph::ParticleSet<D>& p);

  std::vector<sph::GaugeSpec<D>> gauges_;
  sph::GaugeSampler<D> sampler_;
  std::vector<std::unique_ptr<io::CsvTable>> files_;
  std::vector<sph::Real> last_;  // time of the last sample (NaN: never)
  std::vector<NestingRecordPlan> records_;
  std::vector<std::unique_ptr<io::NestingRecordWriter>> record_files_;
  std::vector<sph::Real> record_last_;  // as last_, per record
};

}  // namespace kelp::app
