// Programmatic case building: lattice-filled boxes of fluid and boundary particles, tanks.
#pragma once

#include "sph/particles.hpp"
#include "sph/types.hpp"

namespace kelp::sph {

// All builders place particles on one global lattice x = (k + 1/2) dp (k integer), so that
// blocks, walls and obstacles built separately fit together without gaps or overlaps. A box
// [lo, hi] holds the lattice points strictly inside it (lo, hi on lattice lines multiples of dp
// give exactly (hi - lo)/dp points per axis).
template <int D>
struct LatticeBox {
  Vec<D> lo;
  Vec<D> hi;
};

// Fills a box with particles of `kind`, mass rho0 dp^D, density rho0, velocity zero.
// Returns the number added.
template <int D>
std::size_t add_box(ParticleSet<D>& p, ParticleKind kind, const LatticeBox<D>& box, Real dp,
                    Real rho0, int group = 0);

// Boundary walls of an open-top tank whose inner (fluid) region is [lo, hi]: `layers` layers of
// fixed boundary particles under the bottom (last axis) and outside every side wall, up to
// hi on the last axis. Axes flagged periodic get no walls.
template <int D>
std::size_t add_tank(ParticleSet<D>& p, const LatticeBox<D>& inner, Real dp, Real rho0, int layers,
                     const bool* periodic = nullptr);

// Sets hydrostatic density rho = rho0 (1 + rho0 |g| (z_s - z)/B)^(1/gamma) on particles of the
// given kind below the surface level z_s (last axis); B = c0^2 rho0/gamma.
template <int D>
void set_hydrostatic_density(ParticleSet<D>& p, ParticleKind kind, Real z_surface, Real rho0,
                             Real gamma, Real c0, Real g);

}  // namespace kelp::sph
