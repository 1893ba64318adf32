// In-run gauges of the SPH fluid: velocity and pressure at a point and the free-surface elevation
// on a vertical line, by kernel interpolation over the fluid particles, and a CSV recorder that
// samples them during a run (one CSV per gauge). Definitions: docs/SPH.md, "Gauges".
#pragma once

#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/field_sampler.hpp"
#include "sph/model.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"

namespace kelp::sph {

enum class GaugeQuantity { Velocity, Pressure, Elevation };

// "velocity", "pressure", "elevation" (the words of the case file).
const char* to_string(GaugeQuantity q);
std::optional<GaugeQuantity> gauge_quantity_from_word(const std::string& word);

// One gauge. 2D: point = (x, z), the last axis is vertical in both dimensions.
template <int D>
struct GaugeSpec {
  std::string name;  // used in the CSV file name gauge_<name>.csv
  GaugeQuantity quantity = GaugeQuantity::Pressure;
  Vec<D> point = Vec<D>::Zero();  // [m]; Elevation: only the horizontal coordinates are used
  Real interval = 0;              // [s] between samples; 0: after every time step
};

// Kernel interpolation over the fluid particles of a bound ParticleSet, by a FieldSampler
// (sph/field_sampler.hpp: the fluid fraction S, Shepard-normalised velocity and pressure, the
// free-surface elevation where S crosses 1/2 on the vertical, spray above it ignored) with the
// particles' volumes V_j = m_j / rho_j and Tait EOS pressures.
// Boundary particles are not summed, so within 2h of a wall S is short of the fluid beyond
// the wall and the elevation reads low: place elevation gauges >= 2h from walls. Where no fluid
// particle is within 2h (S = 0) velocity and pressure are NaN; elevation is NaN when the line meets
// no fluid, and the top of the domain when the fluid reaches it. Periodic axes use the nearest
// image.
template <int D>
class GaugeSampler {
 public:
  GaugeSampler(const FluidModel<D>& model, const Domain<D>& domain);

  // Bins p's fluid particles on the current positions and computes their volumes and EOS
  // pressures. Keeps a pointer to p: rebind after p changes.
  void bind(const ParticleSet<D>& p);

  Vec<D> velocity(const Vec<D>& x) const;
  Real pressure(const Vec<D>& x) const;
  Real elevation(const Vec<D>& x) const;
  Real fluid_fraction(const Vec<D>& x) const;  // S(x)

  const ParticleSet<D>* bound() const { return p_; }

 private:
  const FieldSampler<D>& field() const;

  FluidModel<D> model_;
  FieldSampler<D> field_;
  const ParticleSet<D>* p_ = nullptr;
};

// Thrown when a gauge file cannot be written; names the path and the reason.
class GaugeOutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Records gauges to DIR/gauge_<name>.csv, one file per gauge, header with units:
//   velocity:  time_s,vx_m_s,vz_m_s (2D) / time_s,vx_m_s,vy_m_s,vz_m_s (3D)
//   pressure:  time_s,p_Pa
//   elevation: time_s,surface_z_m   (absolute height of the free surface)
// Each row is written whole and flushed; values print with round-trip precision, NaN as "nan".
template <int D>
class GaugeRecorder {
 public:
  GaugeRecorder(const std::string& dir, std::vector<GaugeSpec<D>> gauges,
                const FluidModel<D>& model, const Domain<D>& domain);
  ~GaugeRecorder();
  GaugeRecorder(const GaugeRecorder&) = delete;
  GaugeRecorder& operator=(const GaugeRecorder&) = delete;

  // Samples every gauge that is due at time t: at its first call, then at the first call at or
  // after each multiple of its interval (interval 0: every call). The row carries the actual
  // time t. Binds the sampler only when some gauge is due.
  void record(Real t, const ParticleSet<D>& p);
  // Samples every gauge now, due or not (e.g. the final state).
  void record_all(Real t, const ParticleSet<D>& p);

  const std::vector<GaugeSpec<D>>& gauges() const { return gauges_; }
  const std::vector<std::string>& paths() const { return paths_; }
  static std::string header(GaugeQuantity q);

 private:
  void sample(std::size_t g, Real t);

  std::vector<GaugeSpec<D>> gauges_;
  GaugeSampler<D> sampler_;
  std::vector<std::string> paths_;
  std::vector<std::FILE*> files_;
  std::vector<Real> last_;  // time of the last sample (NaN: never)
};

}  // namespace kelp::sph
