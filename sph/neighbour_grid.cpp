// Cell-linked neighbour search: construction and binning (counting sort, deterministic).
#include "sph/neighbour_grid.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace kelp::sph {

template <int D>
CellGrid<D>::CellGrid(const Domain<D>& domain, Real min_cell, int sub)
    : domain_(domain), sub_(sub) {
  if (!(min_cell > 0))
    throw std::invalid_argument("CellGrid: cell size must be > 0");
  if (sub < 1 || sub > 4)
    throw std::invalid_argument("CellGrid: sub must be 1 to 4");
  long total = 1;
  for (int k = 0; k < D; ++k) {
    length_[k] = domain.hi[k] - domain.lo[k];
    if (!(length_[k] > 0))
      throw std::invalid_argument("CellGrid: domain hi must exceed lo");
    const Real n_coarse = std::floor(length_[k] / min_cell);
    if (domain.periodic[k] && n_coarse < 3) {
      std::ostringstream msg;
      msg << "CellGrid: periodic axis " << k << " is " << length_[k]
          << " m long, which holds fewer than 3 cells of " << min_cell
          << " m (2h); make the periodic length >= 6h";
      throw std::invalid_argument(msg.str());
    }
    // floor(L / (min_cell / sub)) >= sub floor(L / min_cell) >= 3 sub > 2 sub on a periodic
    // axis, so the stencil never meets the same cell twice.
    const Real n = std::floor(length_[k] * sub / min_cell);
    ncell_[k] = std::max(1, static_cast<int>(std::min(n, 1.0e6)));
    csize_[k] = length_[k] / ncell_[k];
    any_periodic_ = any_periodic_ || domain.periodic[k];
    total *= ncell_[k];
  }
  start_.assign(static_cast<std::size_t>(total) + 1, 0);
}

template <int D>
std::array<int, D> CellGrid<D>::cell_index(const Vec<D>& x) const {
  std::array<int, D> c{};
  for (int k = 0; k < D; ++k) {
    const Real f = std::floor((x[k] - domain_.lo[k]) / csize_[k]);
    // Out-of-domain (or non-finite) positions go to the edge cells; the guards report them.
    int ck = (f >= 0 && f < ncell_[k]) ? static_cast<int>(f) : (f >= ncell_[k] ? ncell_[k] - 1 : 0);
    c[k] = ck;
  }
  return c;
}

template <int D>
void CellGrid<D>::build(const std::vector<Vec<D>>& pos) {
  const std::size_t n = pos.size();
  cell_of_slot_.resize(n);
  std::vector<std::size_t> lin(n);
  std::fill(start_.begin(), start_.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_slot_[i] = cell_index(pos[i]);
    std::size_t l = 0;
    std::size_t stride = 1;
    for (int k = 0; k < D; ++k) {
      l += static_cast<std::size_t>(cell_of_slot_[i][k]) * stride;
      stride *= static_cast<std::size_t>(ncell_[k]);
    }
    lin[i] = l;
    ++start_[l + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c)
    start_[c] += start_[c - 1];
  sorted_.resize(n);
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    sorted_[fill[lin[i]]++] = i;
}

template class CellGrid<2>;
template class CellGrid<3>;

}  // namespace kelp::sph
