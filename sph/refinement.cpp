// TwoLevelFluid: the two levels' coupling (definitions in sph/refinement.hpp).
#include "sph/refinement.hpp"

#include "sph/geometry.hpp"
#include "sph/mdbc.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

namespace kelp::sph {

namespace {

// The fraction of the Tait constant B below which a sampled pressure is clamped (a suction
// under -B has no density).
constexpr Real kMinPressureOverB = -0.5;

// Fine particles are erased this far (in fine dp) beyond the band's outer edge, so that a
// particle at rest on the edge is not erased by its jitter.
constexpr Real kEraseBeyondPerDp = 0.5;

// A copy is made only below the coarse level's surface (its fluid fraction there at least this)
// and where no fine particle lies within kCopyMinGapPerDp fine dp of it.
constexpr Real kCopyMinFluidFraction = 0.5;
constexpr Real kCopyMinGapPerDp = 0.5;

// The band's outer layer is refilled (fill_outer_layer) over this fraction of the band's width,
// where no fine particle lies within kFillGapPerDp fine dp of a lattice point (a regular
// lattice leaves no point further than 0.71 dp from a particle in 2D, 0.87 dp in 3D).
constexpr Real kFillLayerPerBand = 0.5;
constexpr Real kFillGapPerDp = 0.95;

// The coarse step is cut to a whole number of fine steps less this fraction, so that the fine
// level's CFL step may shrink that much before it needs an extra step.
constexpr Real kFineStepMargin = 0.005;

// One level's field as the other level samples it: the linearly corrected interpolation
// (FieldSampler::corrected_velocity_and_pressure) of velocity and p - rho0 g.x over the level's
// fluid particles that `keep` selects.
template <int D>
class LevelField {
 public:
  LevelField(const FluidModel<D>& model, const Domain<D>& domain)
      : sampler_(model.kernel, model.opt.dp, domain), eos_(model.eos), g_(model.opt.gravity) {}

  template <class Keep>
  void bind(const ParticleSet<D>& p, Keep keep) {
    std::vector<Vec<D>> pos, vel;
    std::vector<Real> vol, dynamic;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!is_fluid(p.kind[i]) || !keep(p.pos[i]))
        continue;
      pos.push_back(p.pos[i]);
      vel.push_back(p.vel[i]);
      vol.push_back(p.mass[i] / p.rho[i]);
      dynamic.push_back(eos_.pressure(p.rho[i]) - hydrostatic(p.pos[i]));
    }
    sampler_.bind(std::move(pos), std::move(vel), std::move(vol), std::move(dynamic));
  }

  struct Value {
    Vec<D> vel;
    Real rho;
    bool valid;
    Real fluid_fraction;  // S of the sampled level at the point
  };
  Value at(const Vec<D>& x) const {
    const auto s = sampler_.corrected_velocity_and_pressure(x);
    if (!(s.fluid_fraction > 0))
      return {Vec<D>::Zero(), eos_.rho0, false, 0};
    const Real p = std::max(s.pressure + hydrostatic(x), kMinPressureOverB * eos_.b);
    return {s.velocity, eos_.density(p), true, s.fluid_fraction};
  }

 private:
  // rho0 g.x: the hydrostatic pressure up to a constant.
  Real hydrostatic(const Vec<D>& x) const { return eos_.rho0 * g_.dot(x); }

  FieldSampler<D> sampler_;
  TaitEos eos_;
  Vec<D> g_;
};

template <int D>
std::string describe(const Vec<D>& v) {
  std::ostringstream s;
  s.precision(6);
  for (int k = 0; k < D; ++k)
    s << (k ? " " : "") << v[k];
  return s.str();
}

[[noreturn]] void refuse(const std::string& what) {
  throw std::invalid_argument("TwoLevelFluid: " + what);
}

bool close(Real a, Real b) {
  return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
}

}  // namespace

template <int D>
class TwoLevelFluid<D>::Band : public StepModifier<D> {
 public:
  Band(const TwoLevelFluid<D>& owner, const FluidModel<D>& coarse, const Domain<D>& domain)
      : owner_(owner), field_(coarse, domain) {}

  // The coarse field the band follows until the next bind.
  void bind(const ParticleSet<D>& coarse) {
    const RefinementBox<D>& b = owner_.box();
    const Real reach = b.band + 2.0 * field_reach_;
    field_.bind(coarse, [&](const Vec<D>& x) {
      for (int k = 0; k < D; ++k) {
        if (b.interface[k] && (x[k] < b.lo[k] - reach || x[k] > b.hi[k] + reach))
          return false;
      }
      return true;
    });
  }
  void set_reach(Real support) { field_reach_ = support; }
  const LevelField<D>& field() const { return field_; }

  // Band particles take the coarse velocity and density after every fine step. They are
  // integrated as any other fine particle in between (so the fine level's walls and pressure
  // keep them off the bed and ordered); at the band's outer edge, where their support is
  // one-sided, the pass pushes them outwards by about dt^2 |a| / 2 per step, which the outer
  // layer's refill makes good.
  void after_step(Real /*t_new*/, Real /*dt*/, ParticleSet<D>& p) override {
    const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      if (!is_fluid(p.kind[i]) || !owner_.in_band(p.pos[i]))
        continue;
      const auto v = field_.at(p.pos[i]);
      if (!v.valid)
        continue;  // spray beyond the coarse fluid: it keeps its own state
      p.vel[i] = v.vel;
      p.rho[i] = v.rho;
    }
  }

 private:
  const TwoLevelFluid<D>& owner_;
  LevelField<D> field_;
  Real field_reach_ = 0;
  Real floor_ = -std::numeric_limits<Real>::infinity();  // lowest z of a band particle [m]
  std::vector<Vec<D>> start_pos_, start_vel_;            // every slot at the start of the fine step
};

template <int D>
TwoLevelFluid<D>::TwoLevelFluid(Simulation<D> coarse, Simulation<D> fine,
                                const RefinementBox<D>& box)
    : coarse_(std::move(coarse)), fine_(std::move(fine)), box_(box) {
  const FluidModel<D>& mc = coarse_.model();
  const FluidModel<D>& mf = fine_.model();
  if (!close(mc.eos.rho0, mf.eos.rho0) || !close(mc.eos.c0, mf.eos.c0) ||
      !close(mc.eos.gamma, mf.eos.gamma))
    refuse("the levels' equations of state differ (rho0, c0, gamma); both levels need the same");
  if (!(mc.opt.gravity - mf.opt.gravity).isZero(1e-12) || mc.opt.scheme != mf.opt.scheme)
    refuse("the levels' gravity or time scheme differ; both levels need the same");
  if (!(mf.opt.dp < mc.opt.dp)) {
    std::ostringstream s;
    s << "dp fine = " << mf.opt.dp << " m, dp coarse = " << mc.opt.dp
      << " m; allowed: dp fine < dp coarse";
    refuse(s.str());
  }
  bool any = false;
  for (int k = 0; k < D; ++k) {
    if (!(box_.lo[k] < box_.hi[k]))
      refuse("box lo " + describe<D>(box_.lo) + " is not below hi " + describe<D>(box_.hi));
    any = any || box_.interface[k];
  }
  if (!any)
    refuse("the box has no interface axis");
  const Real support_f = 2.0 * mf.h, support_c = 2.0 * mc.h;
  if (box_.band < support_f * (1 - 1e-9)) {
    std::ostringstream s;
    s << "band = " << box_.band << " m; allowed: >= the fine support 2 h = " << support_f << " m";
    refuse(s.str());
  }
  if (box_.coarse_margin < support_c * (1 - 1e-9)) {
    std::ostringstream s;
    s << "coarse_margin = " << box_.coarse_margin
      << " m; allowed: >= the coarse support 2 h = " << support_c << " m";
    refuse(s.str());
  }
  for (int k = 0; k < D; ++k) {
    if (!box_.interface[k])
      continue;
    if (box_.hi[k] - box_.lo[k] <= 2.0 * box_.coarse_margin) {
      std::ostringstream s;
      s << "the box is " << box_.hi[k] - box_.lo[k] << " m along axis " << k
        << "; allowed: wider than twice coarse_margin (" << 2.0 * box_.coarse_margin << " m)";
      refuse(s.str());
    }
    const Domain<D>& df = fine_.domain();
    if (!df.periodic[k] && (df.lo[k] > box_.lo[k] - box_.band - support_f ||
                            df.hi[k] < box_.hi[k] + box_.band + support_f)) {
      std::ostringstream s;
      s << "the fine domain [" << df.lo[k] << ", " << df.hi[k] << "] along axis " << k
        << " must hold the box and its band with 2 h to spare: [" << box_.lo[k] - box_.band << ", "
        << box_.hi[k] + box_.band << "]";
      refuse(s.str());
    }
  }
  band_ = std::make_shared<Band>(*this, mc, coarse_.domain());
  band_->set_reach(support_c);
  fine_.add_modifier(band_);
  band_->bind(coarse_.particles());
  band_->after_step(fine_.time(), 0, fine_.mutable_particles());  // no step yet: values only
  place_fill_points();
  impose_fine_on_coarse();
  record_regions();
}

template <int D>
bool TwoLevelFluid<D>::in_box(const Vec<D>& x) const {
  for (int k = 0; k < D; ++k) {
    if (box_.interface[k] && (x[k] < box_.lo[k] || x[k] > box_.hi[k]))
      return false;
  }
  return true;
}

template <int D>
bool TwoLevelFluid<D>::coarse_is_passive(const Vec<D>& x) const {
  const Real m = box_.coarse_margin;
  for (int k = 0; k < D; ++k) {
    if (box_.interface[k] && (x[k] < box_.lo[k] + m || x[k] > box_.hi[k] - m))
      return false;
  }
  return true;
}

template <int D>
void TwoLevelFluid<D>::step(Real dt_cap) {
  // The coarse step a whole number of the fine level's latest steps (less a margin for the
  // change of its CFL step), so that the fine level fills it with that many equal steps.
  const Real dt_fine = fine_.last_dt().dt, dt_coarse = coarse_.last_dt().dt;
  if (dt_fine > 0 && dt_coarse > 0) {
    const Real fit =
        std::max(Real(1), std::round(dt_coarse / dt_fine)) * dt_fine * (1 - kFineStepMargin);
    dt_cap = dt_cap > 0 ? std::min(dt_cap, fit) : fit;
  }
  coarse_.step(dt_cap);
  const auto t0 = std::chrono::steady_clock::now();
  band_->bind(coarse_.particles());
  counts_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  catch_up_fine();
  exchange();
}

// The fine level to the coarse level's time in equal steps no longer than its latest CFL step
// (Simulation::advance_to would take the remainder of each coarse step as a step of its own).
template <int D>
void TwoLevelFluid<D>::catch_up_fine() {
  const Real t_end = coarse_.time();
  while (t_end - fine_.time() > 1e-12 * std::max(Real(1), t_end)) {
    const Real left = t_end - fine_.time();
    const Real dt = fine_.last_dt().dt;
    const Real steps = dt > 0 ? std::max(Real(1), std::ceil(left / dt * (1 - 1e-9))) : 1;
    fine_.step(left / steps);
  }
}

template <int D>
void TwoLevelFluid<D>::advance_to(Real t_end) {
  while (t_end - time() > 1e-12 * std::max(Real(1), t_end)) {
    const Real left = t_end - time();
    const Real dt = coarse_.last_dt().dt;
    // As Simulation::advance_to: no last sliver step.
    step(dt > 0 && left < 1.5 * dt && left > dt ? 0.5 * left : left);
  }
}

template <int D>
typename TwoLevelFluid<D>::Region TwoLevelFluid<D>::region_of(const Vec<D>& x) const {
  if (in_box(x))
    return Region::Active;
  const Real out = box_.band + kEraseBeyondPerDp * fine_.model().opt.dp;
  for (int k = 0; k < D; ++k) {
    if (box_.interface[k] && (x[k] < box_.lo[k] - out || x[k] > box_.hi[k] + out))
      return Region::Gone;
  }
  return Region::Band;
}

template <int D>
void TwoLevelFluid<D>::record_regions() {
  const ParticleSet<D>& pf = fine_.particles();
  for (std::size_t i = 0; i < pf.size(); ++i) {
    if (!is_fluid(pf.kind[i]))
      continue;
    const auto id = static_cast<std::size_t>(pf.id[i]);
    if (id >= region_.size())
      region_.resize(id + 1, Region::Gone);
    region_[id] = region_of(pf.pos[i]);
  }
}

template <int D>
void TwoLevelFluid<D>::exchange() {
  const auto t0 = std::chrono::steady_clock::now();
  ++counts_.exchanges;
  const ParticleSet<D>& pf = fine_.particles();
  std::vector<char> erase(pf.size(), 0);
  // Slots of the band particles by id, for the twins of particles that went back out.
  std::unordered_map<std::int64_t, std::size_t> band_slot;
  for (std::size_t i = 0; i < pf.size(); ++i) {
    if (is_fluid(pf.kind[i]) && region_of(pf.pos[i]) == Region::Band)
      band_slot.emplace(pf.id[i], i);
  }
  ParticleSet<D> copies;
  std::vector<std::int64_t> copied_from;
  // Where a copy would meet a fine particle (the band's flow is not a rigid translation: near
  // the surface and the bed its particles are not where the conveyor expects), none is made.
  const Real room = kCopyMinGapPerDp * fine_.model().opt.dp;
  CellGrid<D> grid(fine_.domain(), room, 1);
  grid.build(pf.pos);
  auto copy_has_room = [&](const Vec<D>& c) {
    bool free = true;
    grid.for_each_candidate_run_at(c, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end && free; ++k) {
        if (grid.displacement(c, pf.pos[grid.order()[k]]).squaredNorm() < room * room)
          free = false;
      }
    });
    return free;
  };
  for (std::size_t i = 0; i < pf.size(); ++i) {
    if (!is_fluid(pf.kind[i]))
      continue;
    const Vec<D>& x = pf.pos[i];
    const Region now = region_of(x);
    const auto id = static_cast<std::size_t>(pf.id[i]);
    const Region before = id < region_.size() ? region_[id] : now;
    if (now == Region::Gone) {
      erase[i] = 1;
    } else if (before == Region::Band && now == Region::Active) {
      // In through the face nearest to it: its copy enters the band's outer edge.
      int face_axis = -1;
      Real nearest = std::numeric_limits<Real>::infinity(), shift = 0;
      for (int k = 0; k < D; ++k) {
        if (!box_.interface[k])
          continue;
        if (x[k] - box_.lo[k] < nearest) {
          nearest = x[k] - box_.lo[k];
          face_axis = k;
          shift = -box_.band;
        }
        if (box_.hi[k] - x[k] < nearest) {
          nearest = box_.hi[k] - x[k];
          face_axis = k;
          shift = box_.band;
        }
      }
      Vec<D> c = x;
      c[face_axis] += shift;
      const auto v = band_->field().at(c);
      if (v.valid && v.fluid_fraction >= kCopyMinFluidFraction && copy_has_room(c)) {
        copies.add(ParticleKind::Fluid, c, v.vel, v.rho, pf.mass[i]);
        copied_from.push_back(pf.id[i]);
      }
    } else if (before == Region::Active && now == Region::Band) {
      // Back out: its copy, where still in the band, leaves with it.
      const auto twin = twin_.find(pf.id[i]);
      if (twin != twin_.end()) {
        const auto at = band_slot.find(twin->second);
        if (at != band_slot.end())
          erase[at->second] = 1;
        twin_.erase(twin);
      }
    }
  }
  double erased_mass = 0;
  const long erased = static_cast<long>(fine_.erase_fluid_if([&](std::size_t i) {
    if (!erase[i])
      return false;
    erased_mass += pf.mass[i];
    return true;
  }));
  counts_.erased += erased;
  counts_.erased_mass += erased_mass;
  const std::int64_t first = fine_.insert_fluid(copies);
  for (std::size_t k = 0; k < copies.size(); ++k) {
    twin_[copied_from[k]] = first + static_cast<std::int64_t>(k);
    counts_.spawned_mass += copies.mass[k];
  }
  counts_.spawned += static_cast<long>(copies.size());
  fill_outer_layer();
  record_regions();
  impose_fine_on_coarse();
  counts_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Fine lattice points in the band's outer layer (kFillLayerPerBand of the band deep, at least
// one fine dp), along the interface axes' faces, over the box within the fine domain along the
// others.
template <int D>
void TwoLevelFluid<D>::place_fill_points() {
  const Real dp = fine_.model().opt.dp;
  const Real layer = std::max(dp, kFillLayerPerBand * box_.band);
  const Domain<D>& df = fine_.domain();
  Vec<D> lo, hi;
  for (int k = 0; k < D; ++k) {
    lo[k] = box_.interface[k] ? box_.lo[k] - box_.band : std::max(box_.lo[k], df.lo[k]);
    hi[k] = box_.interface[k] ? box_.hi[k] + box_.band : std::min(box_.hi[k], df.hi[k]);
  }
  std::array<long, D> n{};
  long total = 1;
  for (int k = 0; k < D; ++k) {
    n[k] = std::max(0L, static_cast<long>(std::floor((hi[k] - lo[k]) / dp)));
    total *= n[k];
  }
  fill_points_.clear();
  for (long c = 0; c < total; ++c) {
    Vec<D> x;
    long rem = c;
    for (int k = 0; k < D; ++k) {
      x[k] = lo[k] + (static_cast<Real>(rem % n[k]) + 0.5) * dp;
      rem /= n[k];
    }
    bool outer = false;
    for (int k = 0; k < D; ++k) {
      if (box_.interface[k] && (x[k] < lo[k] + layer || x[k] > hi[k] - layer))
        outer = true;
    }
    if (outer)
      fill_points_.push_back(x);
  }
}

// The conveyor's copies are not made where the band's particles are not where it expects (no
// room, above the coarse surface), so the band's outer layer can run short of particles; a
// fill point with no fine particle within kFillGapPerDp fine dp, under the coarse surface, gets
// one with the coarse field's velocity and density and the fine lattice's mass.
template <int D>
void TwoLevelFluid<D>::fill_outer_layer() {
  const ParticleSet<D>& pf = fine_.particles();
  const Real dp = fine_.model().opt.dp, gap = kFillGapPerDp * dp;
  CellGrid<D> grid(fine_.domain(), gap, 1);
  grid.build(pf.pos);
  const Real mass = fine_.model().opt.rho0 * std::pow(dp, D);
  ParticleSet<D> fills;
  for (const Vec<D>& x : fill_points_) {
    bool free = true;
    grid.for_each_candidate_run_at(x, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end && free; ++k) {
        if (grid.displacement(x, pf.pos[grid.order()[k]]).squaredNorm() < gap * gap)
          free = false;
      }
    });
    if (!free)
      continue;
    const auto v = band_->field().at(x);
    if (!v.valid || v.fluid_fraction < kCopyMinFluidFraction)
      continue;
    fills.add(ParticleKind::Fluid, x, v.vel, v.rho, mass);
  }
  fine_.insert_fluid(fills);
  counts_.filled += static_cast<long>(fills.size());
  counts_.filled_mass += mass * static_cast<double>(fills.size());
}

template <int D>
void TwoLevelFluid<D>::impose_fine_on_coarse() {
  LevelField<D> field(fine_.model(), fine_.domain());
  field.bind(fine_.particles(), [&](const Vec<D>& x) { return in_box(x); });
  ParticleSet<D>& pc = coarse_.mutable_particles();
  const auto n = static_cast<std::ptrdiff_t>(pc.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (!is_fluid(pc.kind[i]) || !coarse_is_passive(pc.pos[i]))
      continue;
    const auto v = field.at(pc.pos[i]);
    if (!v.valid)
      continue;
    pc.vel[i] = v.vel;
    pc.rho[i] = v.rho;
  }
}

template <int D>
Simulation<D> make_fine_level(const RefinementBox<D>& box, FluidOptions<D> fine,
                              const Domain<D>& coarse_domain, Real depth, int layers) {
  fine.h_swl = depth;
  const Real bed_z = box.lo[D - 1];
  const Real dp = fine.dp;
  const Real reach = 2.0 * smoothing_length<D>(fine.coefh, dp) + box.band;
  Vec<D> lo = coarse_domain.lo, hi = coarse_domain.hi, bed_lo, bed_hi;
  Domain<D> dom = coarse_domain;
  for (int k = 0; k < D - 1; ++k) {
    if (box.interface[k]) {
      lo[k] = box.lo[k] - box.band;
      hi[k] = box.hi[k] + box.band;
      bed_lo[k] = std::floor((box.lo[k] - reach) / dp) * dp;
      bed_hi[k] = std::ceil((box.hi[k] + reach) / dp) * dp;
      dom.lo[k] = bed_lo[k] - 2 * dp;
      dom.hi[k] = bed_hi[k] + 2 * dp;
      dom.periodic[k] = false;
    } else if (coarse_domain.periodic[k]) {
      bed_lo[k] = lo[k];
      bed_hi[k] = hi[k];
    } else {
      refuse("axis " + std::to_string(k) +
             " is neither an interface of the box nor periodic; the fine level has no side walls");
    }
  }
  if (box.interface[D - 1])
    refuse("the vertical axis cannot be an interface: the box spans the water column");
  lo[D - 1] = bed_z;
  hi[D - 1] = bed_z + depth;
  bed_lo[D - 1] = bed_z - layers * dp;
  bed_hi[D - 1] = bed_z;
  ParticleSet<D> p;
  add_box<D>(p, ParticleKind::Fluid, {lo, hi}, dp, fine.rho0);
  add_box<D>(p, ParticleKind::FixedBoundary, {bed_lo, bed_hi}, dp, fine.rho0);
  if (fine.boundary == BoundaryMethod::Mdbc)
    assign_ghost_offsets<D>(p, solid_box<D>({bed_lo, bed_hi}), dp);
  const FluidModel<D> m = make_fluid_model(fine);
  const Real g = fine.gravity.norm();
  set_hydrostatic_density<D>(p, ParticleKind::Fluid, bed_z + depth, fine.rho0, fine.gamma, m.c0, g);
  set_hydrostatic_density<D>(p, ParticleKind::FixedBoundary, bed_z + depth, fine.rho0, fine.gamma,
                             m.c0, g);
  return Simulation<D>(std::move(p), m, dom);
}

template Simulation<2> make_fine_level<2>(const RefinementBox<2>&, FluidOptions<2>,
                                          const Domain<2>&, Real, int);
template Simulation<3> make_fine_level<3>(const RefinementBox<3>&, FluidOptions<3>,
                                          const Domain<3>&, Real, int);
template class TwoLevelFluid<2>;
template class TwoLevelFluid<3>;

}  // namespace kelp::sph
