// Two-level variable resolution: a coarse fluid over the whole scene and a fine fluid in a
// refinement box, coupled both ways through passive particles (docs/SPH.md, "Variable
// resolution"). Each level is an ordinary uniform-resolution Simulation with its own dp, h,
// neighbour list and time step; this class only moves information between them.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "sph/field_sampler.hpp"
#include "sph/simulation.hpp"

namespace kelp::sph {

// The box B where the fine level is the solution, and the widths of the two overlaps. Along an
// interface axis B's two faces are interfaces with the coarse level; along the others the box
// must span the whole fluid (e.g. from the bed to above every crest on the vertical axis).
template <int D>
struct RefinementBox {
  Vec<D> lo = Vec<D>::Zero();  // [m]
  Vec<D> hi = Vec<D>::Zero();  // [m]
  std::array<bool, D> interface {};
  // Width of the fine level's passive band around B [m]: its particles take the coarse field.
  // At least the fine support 2 h_fine, so that every active fine particle has full support.
  Real band = 0;
  // Coarse fluid particles at least this far inside B [m] take the fine field; at least the
  // coarse support 2 h_coarse, so that the band samples active coarse particles only.
  Real coarse_margin = 0;
};

// What the exchanges moved so far (the fine level's fluid changes by spawned - erased).
struct LevelExchangeCounts {
  long exchanges = 0;
  long spawned = 0;
  long erased = 0;
  double spawned_mass = 0;  // [kg] (kg/m in 2D)
  double erased_mass = 0;   // [kg]
  double seconds = 0;       // wall time of the exchanges and the band's sampling [s]
};

// One step of the pair: the coarse level takes its own CFL step to t^{n+1}; the fine level
// steps to the same time (its own, smaller steps: multi-rate), its band particles taking the
// coarse field at t^{n+1} after each of its steps; then the exchange, a conveyor belt as in
// open boundaries (Tafuni et al. 2018, CMAME 342):
//   1. a band particle that has entered B since the last exchange leaves a copy `band` behind
//      it (across the face it came through, so at the band's outer edge), with its mass and the
//      coarse field's velocity and density there: the band keeps its particles, and what flows
//      into B is what the band takes in from the coarse level;
//   2. an active particle that has gone back out into the band takes its copy with it (erased,
//      if it is still in the band): flow that reverses at the face (waves, jitter at rest)
//      creates nothing;
//   3. fine particles that have left the band outwards (half a fine dp beyond its edge) are
//      erased;
//   4. coarse fluid particles deeper than coarse_margin inside B take the fine field.
// The fields are Shepard interpolations of velocity and of p - rho0 g.x (the hydrostatic part
// taken out and added back at the target point, so a hydrostatic column is carried exactly
// whatever the kernel's one-sided support at a bed or surface); the density is the EOS's at the
// pressure. Both levels must share the EOS (rho0, c0, gamma), gravity and time scheme, with dp
// fine < dp coarse (std::invalid_argument otherwise).
template <int D>
class TwoLevelFluid {
 public:
  TwoLevelFluid(Simulation<D> coarse, Simulation<D> fine, const RefinementBox<D>& box);
  TwoLevelFluid(const TwoLevelFluid&) = delete;  // the band modifier refers to this object
  TwoLevelFluid& operator=(const TwoLevelFluid&) = delete;

  void step(Real dt_cap = 0);
  // Steps until the coarse level's time reaches t_end (its last step shortened).
  void advance_to(Real t_end);

  Real time() const { return coarse_.time(); }
  const Simulation<D>& coarse() const { return coarse_; }
  const Simulation<D>& fine() const { return fine_; }
  Simulation<D>& mutable_coarse() { return coarse_; }
  Simulation<D>& mutable_fine() { return fine_; }
  const RefinementBox<D>& box() const { return box_; }
  const LevelExchangeCounts& counts() const { return counts_; }

  // Where each level is the solution: inside B the fine level, outside it the coarse one.
  bool in_box(const Vec<D>& x) const;
  // Inside B widened by the band along the interface axes (the fine level's extent).
  bool in_fine_extent(const Vec<D>& x) const;
  // In the fine level's passive band (inside its extent, outside B).
  bool in_band(const Vec<D>& x) const { return in_fine_extent(x) && !in_box(x); }
  // A coarse particle that takes the fine field (deeper than coarse_margin inside B).
  bool coarse_is_passive(const Vec<D>& x) const;

  class Band;  // the fine level's StepModifier that imposes the coarse field on the band

 private:
  enum class Region : std::uint8_t { Active, Band, Gone };
  Region region_of(const Vec<D>& x) const;
  void record_regions();  // region_ of every fine fluid particle now
  void catch_up_fine();
  void exchange();
  void impose_fine_on_coarse();

  Simulation<D> coarse_;
  Simulation<D> fine_;
  RefinementBox<D> box_;
  std::shared_ptr<Band> band_;
  LevelExchangeCounts counts_;
  std::vector<Region> region_;                           // by fine id, at the last exchange
  std::unordered_map<std::int64_t, std::int64_t> twin_;  // fine id -> id of its copy
};

}  // namespace kelp::sph
