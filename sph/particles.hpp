// Structure-of-arrays particle storage: one array per field, all indexed by the same slot.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/types.hpp"

namespace kelp::sph {

template <int D>
struct ParticleSet {
  std::vector<Vec<D>> pos;         // [m]
  std::vector<Vec<D>> vel;         // [m/s]
  std::vector<Real> rho;           // [kg/m^3]
  std::vector<Real> mass;          // [kg] (per unit length in 2D: kg/m)
  std::vector<ParticleKind> kind;  //
  std::vector<std::int64_t> id;    // stable id (slots are reordered by cell; ids are not)
  std::vector<int> group;          // motion group of moving boundaries (0 otherwise)
  std::vector<Vec<D>> pos0;        // reference position for imposed motion
  std::vector<Vec<D>> ghost;       // mDBC ghost node offset x_g - x_b (zero for fluid)

  std::size_t size() const { return pos.size(); }

  // Appends one particle; its id is its insertion index.
  void add(ParticleKind k, const Vec<D>& x, const Vec<D>& v, Real density, Real m, int grp = 0) {
    id.push_back(static_cast<std::int64_t>(pos.size()));
    pos.push_back(x);
    vel.push_back(v);
    rho.push_back(density);
    mass.push_back(m);
    kind.push_back(k);
    group.push_back(grp);
    pos0.push_back(x);
    ghost.push_back(Vec<D>::Zero());
  }

  // Reorders every field: new slot k holds what old slot order[k] held (slots not listed are
  // dropped).
  void permute(const std::vector<std::size_t>& order);

  // Slot of the particle with a given id (linear search; diagnostics and tests only).
  std::size_t slot_of(std::int64_t pid) const;

  std::size_t count(ParticleKind k) const;
};

// Applies `order` (new[k] = old[order[k]]) to one array; an `order` shorter than the array
// keeps only the slots it lists (removal).
template <class T>
void apply_permutation(std::vector<T>& a, const std::vector<std::size_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    out[k] = a[order[k]];
  a.swap(out);
}

template <int D>
void ParticleSet<D>::permute(const std::vector<std::size_t>& order) {
  apply_permutation(pos, order);
  apply_permutation(vel, order);
  apply_permutation(rho, order);
  apply_permutation(mass, order);
  apply_permutation(kind, order);
  apply_permutation(id, order);
  apply_permutation(group, order);
  apply_permutation(pos0, order);
  apply_permutation(ghost, order);
}

template <int D>
std::size_t ParticleSet<D>::slot_of(std::int64_t pid) const {
  for (std::size_t k = 0; k < id.size(); ++k) {
    if (id[k] == pid)
      return k;
  }
  return id.size();
}

template <int D>
std::size_t ParticleSet<D>::count(ParticleKind k) const {
  std::size_t n = 0;
  for (auto x : kind)
    n += (x == k) ? 1 : 0;
  return n;
}

}  // namespace kelp::sph
