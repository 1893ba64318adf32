// Cell-linked neighbour search: cells of size >= 2h/sub over a box domain, periodic per axis;
// the stencil reaches sub cells each way ((2 sub + 1)^D cells).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "sph/types.hpp"

namespace kelp::sph {

// The simulation box. Particles must stay inside it on non-periodic axes (a guard checks);
// on periodic axes positions are wrapped into [lo, hi).
template <int D>
struct Domain {
  Vec<D> lo = Vec<D>::Zero();
  Vec<D> hi = Vec<D>::Ones();
  std::array<bool, D> periodic{};  // all false by default
};

template <int D>
class CellGrid {
 public:
  // The search radius is `min_cell` (2h for SPH); a periodic axis must hold >= 3 of it. Cells
  // are at least min_cell / sub wide and the stencil reaches `sub` cells each way: sub = 1 is
  // the classic 3^D stencil of 2h cells, sub = 2 cells of h and a 5^D stencil (fewer
  // candidates per real neighbour: 125 h^3 against 216 h^3 of searched volume in 3D).
  CellGrid(const Domain<D>& domain, Real min_cell, int sub = 1);

  // Bins the positions (stable counting sort by linear cell index).
  void build(const std::vector<Vec<D>>& pos);

  // Particle slots in cell order (a permutation of 0..n-1); after ParticleSet::permute(order())
  // and a rebuild it is the identity.
  const std::vector<std::size_t>& order() const { return sorted_; }

  const Domain<D>& domain() const { return domain_; }
  const std::array<int, D>& cells() const { return ncell_; }
  Real cell_size(int axis) const { return csize_[axis]; }

  // x_a - x_b, nearest periodic image on periodic axes.
  Vec<D> displacement(const Vec<D>& a, const Vec<D>& b) const {
    Vec<D> d = a - b;
    for (int k = 0; k < D; ++k) {
      if (!domain_.periodic[k])
        continue;
      // Both positions lie in [lo, hi), so one shift gives the nearest image.
      if (d[k] > 0.5 * length_[k]) {
        d[k] -= length_[k];
      } else if (d[k] < -0.5 * length_[k]) {
        d[k] += length_[k];
      }
    }
    return d;
  }

  // Wraps a position into [lo, hi) on periodic axes.
  void wrap(Vec<D>& x) const {
    for (int k = 0; k < D; ++k) {
      if (!domain_.periodic[k])
        continue;
      x[k] -= length_[k] * std::floor((x[k] - domain_.lo[k]) / length_[k]);
      if (x[k] >= domain_.hi[k])
        x[k] = domain_.lo[k];  // round-off at the upper edge
    }
  }

  // Calls f(begin, end) for each run of consecutive stencil cells around slot i's cell: the
  // candidates are order()[begin .. end). Runs are along axis 0 (cells contiguous in memory),
  // in a fixed order (axis 0 fastest), so every particle sees its candidates in a fixed order.
  template <class F>
  void for_each_candidate_run(std::size_t i, F&& f) const {
    for_each_run_around(cell_of_slot_[i], f);
  }

  // The same runs around the cell that holds the point x (a point query, e.g. mDBC ghost
  // nodes): every particle within min_cell of x is among the candidates. x outside the domain
  // on a non-periodic axis is taken to the edge cell (then only candidates near the edge).
  template <class F>
  void for_each_candidate_run_at(const Vec<D>& x, F&& f) const {
    for_each_run_around(cell_index(x), f);
  }

  // Calls f(j, x_i - x_j, |x_i - x_j|^2) for every particle j (j != i included or not: all
  // candidates, i itself too) in the stencil cells around i's cell. The caller filters by
  // radius.
  template <class F>
  void for_each_candidate(std::size_t i, const std::vector<Vec<D>>& pos, F&& f) const {
    const Vec<D>& xi = pos[i];
    for_each_candidate_run(i, [&](std::size_t begin, std::size_t end) {
      for (std::size_t s = begin; s < end; ++s) {
        const std::size_t j = sorted_[s];
        const Vec<D> d = any_periodic_ ? displacement(xi, pos[j]) : Vec<D>(xi - pos[j]);
        f(j, d, d.squaredNorm());
      }
    });
  }

  bool any_periodic() const { return any_periodic_; }

 private:
  template <class F>
  void for_each_run_around(const std::array<int, D>& ci, F& f) const {
    const int w = 2 * sub_ + 1;
    int n_off = 1;
    for (int k = 1; k < D; ++k)
      n_off *= w;
    for (int o = 0; o < n_off; ++o) {
      int rem = o;
      long base = 0;
      long stride = ncell_[0];
      bool skip = false;
      for (int k = 1; k < D; ++k) {
        int c = ci[k] + (rem % w) - sub_;
        rem /= w;
        if (c < 0 || c >= ncell_[k]) {
          if (!domain_.periodic[k]) {
            skip = true;
            break;
          }
          c = (c + ncell_[k]) % ncell_[k];
        }
        base += c * stride;
        stride *= ncell_[k];
      }
      if (skip)
        continue;
      int run_lo = -1, run_hi = -2;
      for (int dx = -sub_; dx <= sub_; ++dx) {
        int c = ci[0] + dx;
        if (c < 0 || c >= ncell_[0]) {
          if (!domain_.periodic[0])
            continue;
          c = (c + ncell_[0]) % ncell_[0];
        }
        if (c == run_hi + 1) {
          run_hi = c;
          continue;
        }
        if (run_lo >= 0)
          f(start_[base + run_lo], start_[base + run_hi + 1]);
        run_lo = run_hi = c;
      }
      if (run_lo >= 0)
        f(start_[base + run_lo], start_[base + run_hi + 1]);
    }
  }

  std::array<int, D> cell_index(const Vec<D>& x) const;

  Domain<D> domain_;
  bool any_periodic_ = false;
  int sub_ = 1;
  std::array<int, D> ncell_{};
  Vec<D> csize_;
  Vec<D> length_;
  std::vector<std::size_t> start_;   // size ncells + 1
  std::vector<std::size_t> sorted_;  // slots in cell order
  std::vector<std::array<int, D>> cell_of_slot_;
};

}  // namespace kelp::sph
