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
// must span the whole fluid. On the vertical axis lo is the bed (flat: make_fine_level builds
// it there) and hi above every crest.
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
  long filled = 0;          // particles added to the band's outer layer where it ran short
  double filled_mass = 0;   // [kg]
  double seconds = 0;       // wall time of the exchanges and the band's sampling [s]
};

// One step of the pair: the coarse level takes its own CFL step to t^{n+1}; the fine level
// steps to the same time (its own, smaller steps: multi-rate), its band particles taking the
// coarse field's velocity and density at t^{n+1} after each of its steps (they are integrated
// as any other fine particle in between); then the exchange, a conveyor belt as in
// open boundaries (Tafuni et al. 2018, CMAME 342):
//   1. a band particle that has entered B since the last exchange leaves a copy `band` behind
//      it (across the face it came through, so at the band's outer edge), with its mass and the
//      coarse field's velocity and density there: the band keeps its particles, and what flows
//      into B is what the band takes in from the coarse level. No copy is made above the coarse
//      level's surface (its fluid fraction under 1/2) or within half a fine dp of a fine
//      particle (where the band's flow has not moved as a rigid translation);
//   2. an active particle that has gone back out into the band takes its copy with it (erased,
//      if it is still in the band): flow that reverses at the face (waves, jitter at rest)
//      creates nothing;
//   3. fine particles that have left the band outwards (half a fine dp beyond its edge) are
//      erased, and fine lattice points of the band's outer half with no fine particle within
//      0.95 fine dp, under the coarse surface, get one (the copies of step 1 are not made where
//      the band has not moved as the conveyor assumes, so the band would run short);
//   4. coarse fluid particles deeper than coarse_margin inside B take the fine field (and are
//      integrated by the coarse level as any other particle until the next exchange, so that
//      its pressure keeps them ordered and its walls stop them).
// The fields are linearly corrected interpolations (FieldSampler::corrected_velocity_and_pressure:
// exact for linear fields, so the normal velocity falls towards a bed) of velocity and of
// p - rho0 g.x (the hydrostatic part taken out and added back at the target point, so a
// hydrostatic column is carried exactly whatever the kernel's one-sided support at a bed or
// surface); the density is the EOS's at the pressure. Both levels must share the EOS (rho0, c0,
// gamma), gravity and time scheme, with dp fine < dp coarse (std::invalid_argument otherwise).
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

  enum class Region : std::uint8_t { Active, Band, Gone };  // of a fine particle
  Region region_of(const Vec<D>& x) const;
  // Where each level is the solution: inside B the fine level, outside it the coarse one.
  bool in_box(const Vec<D>& x) const;
  // In the fine level's passive band: outside B, inside its extent or less than half a fine dp
  // beyond it (where a particle leaving the band is erased at the next exchange).
  bool in_band(const Vec<D>& x) const { return region_of(x) == Region::Band; }
  // A coarse particle that takes the fine field (deeper than coarse_margin inside B).
  bool coarse_is_passive(const Vec<D>& x) const;

  class Band;  // the fine level's StepModifier that imposes the coarse field on the band

 private:
  void record_regions();  // region_ of every fine fluid particle now
  void catch_up_fine();
  void exchange();
  void place_fill_points();
  void fill_outer_layer();
  void impose_fine_on_coarse();

  Simulation<D> coarse_;
  Simulation<D> fine_;
  RefinementBox<D> box_;
  std::shared_ptr<Band> band_;
  LevelExchangeCounts counts_;
  std::vector<Region> region_;                           // by fine id, at the last exchange
  std::unordered_map<std::int64_t, std::int64_t> twin_;  // fine id -> id of its copy
  std::vector<Vec<D>> fill_points_;                      // fine lattice of the band's outer layer
};

// The fine level of a box over its flat bed (z = box.lo's), for a scene whose water is at rest
// `depth` deep: fine fluid on the fine lattice over B and its band below the still level, a bed
// of `layers` layers reaching 2 h past the band, hydrostatic density (as a coarse level built at
// rest has), mDBC ghost offsets of the bed when the options ask for mDBC. Its domain is the
// coarse domain's along the axes that are not interfaces (periodicity included), and the band
// with the bed's reach and 2 dp along the interface axes. A horizontal axis that is not an
// interface must be periodic in the coarse domain (the fine level has no side walls);
// std::invalid_argument otherwise.
template <int D>
Simulation<D> make_fine_level(const RefinementBox<D>& box, FluidOptions<D> fine,
                              const Domain<D>& coarse_domain, Real depth, int layers = 3);

}  // namespace kelp::sph
