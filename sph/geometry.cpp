// Programmatic case building on one global particle lattice.
#include "sph/geometry.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace kelp::sph {

namespace {
template <int D>
std::array<long, D> first_index(const Vec<D>& lo, Real dp) {
  std::array<long, D> k{};
  for (int a = 0; a < D; ++a)
    k[a] = static_cast<long>(std::ceil(lo[a] / dp - 0.5 + 1e-9));
  return k;
}
template <int D>
std::array<long, D> last_index(const Vec<D>& hi, Real dp) {
  std::array<long, D> k{};
  for (int a = 0; a < D; ++a)
    k[a] = static_cast<long>(std::floor(hi[a] / dp - 0.5 - 1e-9));
  return k;
}

// Calls f(x) for every lattice point strictly inside [lo, hi].
template <int D, class F>
void for_each_lattice_point(const Vec<D>& lo, const Vec<D>& hi, Real dp, F&& f) {
  const auto k0 = first_index<D>(lo, dp);
  const auto k1 = last_index<D>(hi, dp);
  for (int a = 0; a < D; ++a) {
    if (k1[a] < k0[a])
      return;
  }
  std::array<long, D> k = k0;
  while (true) {
    Vec<D> x;
    for (int a = 0; a < D; ++a)
      x[a] = (static_cast<Real>(k[a]) + 0.5) * dp;
    f(x);
    int a = 0;
    while (a < D) {
      if (++k[a] <= k1[a])
        break;
      k[a] = k0[a];
      ++a;
    }
    if (a == D)
      break;
  }
}

template <int D>
bool inside(const Vec<D>& x, const Vec<D>& lo, const Vec<D>& hi) {
  for (int a = 0; a < D; ++a) {
    if (x[a] <= lo[a] || x[a] >= hi[a])
      return false;
  }
  return true;
}
}  // namespace

template <int D>
std::size_t add_box(ParticleSet<D>& p, ParticleKind kind, const LatticeBox<D>& box, Real dp,
                    Real rho0, int group) {
  if (!(dp > 0))
    throw std::invalid_argument("add_box: dp must be > 0");
  const Real m = rho0 * std::pow(dp, D);
  std::size_t n = 0;
  for_each_lattice_point<D>(box.lo, box.hi, dp, [&](const Vec<D>& x) {
    p.add(kind, x, Vec<D>::Zero(), rho0, m, group);
    ++n;
  });
  return n;
}

template <int D>
std::size_t add_tank(ParticleSet<D>& p, const LatticeBox<D>& inner, Real dp, Real rho0, int layers,
                     const bool* periodic) {
  Vec<D> lo = inner.lo, hi = inner.hi;
  const Real t = layers * dp;
  for (int a = 0; a < D; ++a) {
    const bool per = periodic && periodic[a];
    if (a == D - 1) {
      lo[a] -= t;  // bottom only; open top
    } else if (!per) {
      lo[a] -= t;
      hi[a] += t;
    }
  }
  const Real m = rho0 * std::pow(dp, D);
  std::size_t n = 0;
  for_each_lattice_point<D>(lo, hi, dp, [&](const Vec<D>& x) {
    if (inside<D>(x, inner.lo, inner.hi))
      return;
    p.add(ParticleKind::FixedBoundary, x, Vec<D>::Zero(), rho0, m);
    ++n;
  });
  return n;
}

template <int D>
void set_hydrostatic_density(ParticleSet<D>& p, ParticleKind kind, Real z_surface, Real rho0,
                             Real gamma, Real c0, Real g) {
  const Real b = c0 * c0 * rho0 / gamma;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != kind)
      continue;
    const Real depth = z_surface - p.pos[i][D - 1];
    if (depth <= 0)
      continue;
    p.rho[i] = rho0 * std::pow(1.0 + rho0 * g * depth / b, 1.0 / gamma);
  }
}

template std::size_t add_box<2>(ParticleSet<2>&, ParticleKind, const LatticeBox<2>&, Real, Real,
                                int);
template std::size_t add_box<3>(ParticleSet<3>&, ParticleKind, const LatticeBox<3>&, Real, Real,
                                int);
template std::size_t add_tank<2>(ParticleSet<2>&, const LatticeBox<2>&, Real, Real, int,
                                 const bool*);
template std::size_t add_tank<3>(ParticleSet<3>&, const LatticeBox<3>&, Real, Real, int,
                                 const bool*);
template void set_hydrostatic_density<2>(ParticleSet<2>&, ParticleKind, Real, Real, Real, Real,
                                         Real);
template void set_hydrostatic_density<3>(ParticleSet<3>&, ParticleKind, Real, Real, Real, Real,
                                         Real);

}  // namespace kelp::sph
