// Cell-linked neighbour search equals brute force (minimal image), with and without periodic
// axes, in 2D and 3D; cell reordering gives an identity order after permuting.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"

namespace kelp::sph {
namespace {

template <int D>
std::vector<Vec<D>> random_points(const Domain<D>& dom, std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::vector<Vec<D>> x(n);
  for (auto& p : x) {
    for (int a = 0; a < D; ++a) {
      std::uniform_real_distribution<Real> u(dom.lo[a], dom.hi[a]);
      p[a] = u(gen);
    }
  }
  return x;
}

template <int D>
void compare(const Domain<D>& dom, Real h, std::size_t n, unsigned seed, int sub = 1) {
  const auto x = random_points<D>(dom, n, seed);
  CellGrid<D> grid(dom, 2 * h, sub);
  grid.build(x);
  const Real r2max = 4 * h * h;
  long pairs = 0, across = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::size_t> cell, brute;
    grid.for_each_candidate(i, x, [&](std::size_t j, const Vec<D>& d, Real r2) {
      if (j != i && r2 < r2max) {
        cell.push_back(j);
        EXPECT_NEAR((d - grid.displacement(x[i], x[j])).norm(), 0.0, 1e-15);
      }
    });
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i)
        continue;
      Vec<D> d = x[i] - x[j];
      for (int a = 0; a < D; ++a) {
        const Real len = dom.hi[a] - dom.lo[a];
        if (dom.periodic[a])
          d[a] -= len * std::round(d[a] / len);
      }
      if (d.squaredNorm() < r2max) {
        brute.push_back(j);
        if ((x[i] - x[j]).squaredNorm() >= r2max)
          ++across;
      }
    }
    std::sort(cell.begin(), cell.end());
    std::sort(brute.begin(), brute.end());
    ASSERT_EQ(cell, brute) << "particle " << i;
    pairs += static_cast<long>(brute.size());
  }
  EXPECT_GT(pairs, static_cast<long>(n));
  bool any_periodic = false;
  for (bool b : dom.periodic)
    any_periodic = any_periodic || b;
  if (any_periodic) {
    EXPECT_GT(across, 0) << "no pair across the periodic boundary was tested";
  }
}

TEST(SphNeighbours, BruteForce2D) {
  Domain<2> dom;
  dom.lo = Vec<2>(0, 0);
  dom.hi = Vec<2>(1.0, 0.5);
  compare<2>(dom, 0.03, 2000, 1);
}

TEST(SphNeighbours, BruteForce2DPeriodicX) {
  Domain<2> dom;
  dom.lo = Vec<2>(-0.2, 0);
  dom.hi = Vec<2>(0.8, 0.5);
  dom.periodic = {true, false};
  compare<2>(dom, 0.03, 2000, 2);
}

TEST(SphNeighbours, BruteForce2DPeriodicXY) {
  Domain<2> dom;
  dom.lo = Vec<2>(0, 0);
  dom.hi = Vec<2>(0.37, 0.29);  // lengths not multiples of 2h: cells stretched
  dom.periodic = {true, true};
  compare<2>(dom, 0.02, 1500, 3);
}

TEST(SphNeighbours, BruteForce3DPeriodicXY) {
  Domain<3> dom;
  dom.lo = Vec<3>(0, 0, 0);
  dom.hi = Vec<3>(0.5, 0.3, 0.4);
  dom.periodic = {true, true, false};
  compare<3>(dom, 0.03, 2500, 4);
}

TEST(SphNeighbours, BruteForce3DPeriodicMinimumCells) {
  Domain<3> dom;
  dom.lo = Vec<3>(0, 0, 0);
  dom.hi = Vec<3>(0.19, 0.2, 0.2);  // 3 cells on the periodic axes
  dom.periodic = {true, true, false};
  compare<3>(dom, 0.03, 1500, 5);
}

// Cells of h (sub = 2, the solver's default) and of 2h/3 with the wider stencil, including
// the minimum periodic length (3 x 2h: 6 cells of h against a 5-cell stencil).
TEST(SphNeighbours, BruteForceSubdividedCells) {
  Domain<2> d2;
  d2.lo = Vec<2>(0, 0);
  d2.hi = Vec<2>(0.37, 0.29);
  d2.periodic = {true, true};
  compare<2>(d2, 0.02, 1500, 6, 2);
  compare<2>(d2, 0.02, 1500, 7, 3);
  Domain<3> d3;
  d3.lo = Vec<3>(0, 0, 0);
  d3.hi = Vec<3>(0.19, 0.2, 0.2);
  d3.periodic = {true, true, false};
  compare<3>(d3, 0.03, 1500, 8, 2);
  Domain<3> d3n;
  d3n.lo = Vec<3>(0, 0, 0);
  d3n.hi = Vec<3>(0.5, 0.3, 0.4);
  compare<3>(d3n, 0.03, 2500, 9, 2);
}

TEST(SphNeighbours, PeriodicAxisTooShortIsRejected) {
  Domain<2> dom;
  dom.hi = Vec<2>(0.1, 1.0);
  dom.periodic = {true, false};
  EXPECT_THROW(CellGrid<2>(dom, 0.04), std::invalid_argument);
}

TEST(SphNeighbours, ReorderByCellGivesIdentity) {
  Domain<2> dom;
  dom.hi = Vec<2>(1.0, 1.0);
  ParticleSet<2> p;
  for (const auto& x : random_points<2>(dom, 500, 6))
    p.add(ParticleKind::Fluid, x, x, 1, 1);
  CellGrid<2> grid(dom, 0.05);
  grid.build(p.pos);
  p.permute(grid.order());
  grid.build(p.pos);
  for (std::size_t k = 0; k < p.size(); ++k) {
    ASSERT_EQ(grid.order()[k], k);
    EXPECT_EQ(p.vel[k], p.pos[k]);  // fields moved together
  }
}

TEST(SphNeighbours, WrapIntoPeriodicBox) {
  Domain<2> dom;
  dom.lo = Vec<2>(-1, 0);
  dom.hi = Vec<2>(1, 1);
  dom.periodic = {true, false};
  CellGrid<2> grid(dom, 0.1);
  Vec<2> x(1.25, 0.5);
  grid.wrap(x);
  EXPECT_NEAR(x[0], -0.75, 1e-15);
  x = Vec<2>(-3.5, 0.5);
  grid.wrap(x);
  EXPECT_NEAR(x[0], 0.5, 1e-15);
  EXPECT_NEAR(grid.displacement(Vec<2>(0.95, 0), Vec<2>(-0.95, 0))[0], -0.1, 1e-12);
}

}  // namespace
}  // namespace kelp::sph
