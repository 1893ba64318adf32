// Gauges: kernel interpolation of velocity, pressure and fluid fraction at arbitrary points over
// the fluid particles (own 2h cell grid) and the free-surface search.
#include "sph/gauges.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kelp::sph {

namespace {

constexpr Real kSurfaceFraction = 0.5;           // S = 1/2 defines the free surface
constexpr Real kScanStepPerDp = 0.25;            // elevation scan step, in dp
constexpr Real kBisectionTolerancePerDp = 1e-6;  // elevation refinement, in dp

}  // namespace

// --- sampler -------------------------------------------------------------------------------

template <int D>
GaugeSampler<D>::GaugeSampler(const FluidModel<D>& model, const Domain<D>& domain)
    : model_(model), domain_(domain) {
  const Real support = model_.kernel.support();
  for (int k = 0; k < D; ++k) {
    length_[k] = domain_.hi[k] - domain_.lo[k];
    if (!(length_[k] > 0))
      throw std::invalid_argument("GaugeSampler: the domain is empty on axis " + std::to_string(k));
    ncell_[k] = std::max(1, static_cast<int>(std::floor(length_[k] / support)));
    csize_[k] = length_[k] / ncell_[k];
  }
}

template <int D>
Vec<D> GaugeSampler<D>::nearest_image(const Vec<D>& d_in) const {
  Vec<D> d = d_in;
  for (int k = 0; k < D; ++k) {
    if (!domain_.periodic[k])
      continue;
    d[k] -= length_[k] * std::round(d[k] / length_[k]);
  }
  return d;
}

template <int D>
void GaugeSampler<D>::bind(const ParticleSet<D>& p) {
  p_ = &p;
  long ncells = 1;
  for (int k = 0; k < D; ++k)
    ncells *= ncell_[k];
  std::vector<long> cell_of;
  std::vector<std::size_t> fluid;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i]))
      continue;
    long c = 0, stride = 1;
    for (int k = 0; k < D; ++k) {
      Real x = p.pos[i][k];
      if (domain_.periodic[k])
        x -= length_[k] * std::floor((x - domain_.lo[k]) / length_[k]);
      const int ck = std::clamp(static_cast<int>(std::floor((x - domain_.lo[k]) / csize_[k])), 0,
                                ncell_[k] - 1);
      c += ck * stride;
      stride *= ncell_[k];
    }
    fluid.push_back(i);
    cell_of.push_back(c);
  }
  start_.assign(static_cast<std::size_t>(ncells) + 1, 0);
  for (long c : cell_of)
    ++start_[static_cast<std::size_t>(c) + 1];
  for (std::size_t c = 1; c < start_.size(); ++c)
    start_[c] += start_[c - 1];
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  const std::size_t n = fluid.size();
  pos_.resize(n);
  vel_.resize(n);
  vol_.resize(n);
  press_.resize(n);
  for (std::size_t f = 0; f < n; ++f) {
    const std::size_t i = fluid[f];
    const std::size_t k = fill[static_cast<std::size_t>(cell_of[f])]++;
    pos_[k] = p.pos[i];
    vel_[k] = p.vel[i];
    vol_[k] = p.mass[i] / p.rho[i];
    press_[k] = model_.eos.pressure(p.rho[i]);
  }
}

template <int D>
template <class F>
void GaugeSampler<D>::for_each_near(const Vec<D>& x_in, F&& f) const {
  if (p_ == nullptr)
    throw std::logic_error("GaugeSampler: bind() a particle set before sampling");
  Vec<D> x = x_in;
  std::array<int, D> c{};
  for (int k = 0; k < D; ++k) {
    if (domain_.periodic[k])
      x[k] -= length_[k] * std::floor((x[k] - domain_.lo[k]) / length_[k]);
    c[k] = std::clamp(static_cast<int>(std::floor((x[k] - domain_.lo[k]) / csize_[k])), 0,
                      ncell_[k] - 1);
  }
  // Distinct neighbour cells per axis (a periodic axis with fewer than 3 cells wraps onto
  // itself: each cell is visited once).
  std::array<std::array<int, 3>, D> cells{};
  std::array<int, D> count{};
  for (int k = 0; k < D; ++k) {
    for (int o = -1; o <= 1; ++o) {
      int ck = c[k] + o;
      if (ck < 0 || ck >= ncell_[k]) {
        if (!domain_.periodic[k])
          continue;
        ck = (ck + ncell_[k]) % ncell_[k];
      }
      bool seen = false;
      for (int s = 0; s < count[k]; ++s)
        seen = seen || cells[k][s] == ck;
      if (!seen)
        cells[k][count[k]++] = ck;
    }
  }
  const Real r2max = model_.kernel.support() * model_.kernel.support();
  std::array<int, D> idx{};
  while (true) {
    long cell = 0, stride = 1;
    for (int k = 0; k < D; ++k) {
      cell += cells[k][idx[k]] * stride;
      stride *= ncell_[k];
    }
    for (std::size_t j = start_[static_cast<std::size_t>(cell)];
         j < start_[static_cast<std::size_t>(cell) + 1]; ++j) {
      const Vec<D> d = nearest_image(x - pos_[j]);
      const Real r2 = d.squaredNorm();
      if (r2 < r2max)
        f(j, model_.kernel.w(std::sqrt(r2)));
    }
    int k = 0;
    while (k < D) {
      if (++idx[k] < count[k])
        break;
      idx[k] = 0;
      ++k;
    }
    if (k == D)
      break;
  }
}

template <int D>
Real GaugeSampler<D>::fluid_fraction(const Vec<D>& x) const {
  Real s = 0;
  for_each_near(x, [&](std::size_t j, Real w) { s += vol_[j] * w; });
  return s;
}

template <int D>
Vec<D> GaugeSampler<D>::velocity(const Vec<D>& x) const {
  Real s = 0;
  Vec<D> v = Vec<D>::Zero();
  for_each_near(x, [&](std::size_t j, Real w) {
    s += vol_[j] * w;
    v += (vol_[j] * w) * vel_[j];
  });
  if (!(s > 0))
    return Vec<D>::Constant(std::numeric_limits<Real>::quiet_NaN());
  return v / s;
}

template <int D>
Real GaugeSampler<D>::pressure(const Vec<D>& x) const {
  Real s = 0, pr = 0;
  for_each_near(x, [&](std::size_t j, Real w) {
    s += vol_[j] * w;
    pr += vol_[j] * w * press_[j];
  });
  if (!(s > 0))
    return std::numeric_limits<Real>::quiet_NaN();
  return pr / s;
}

template <int D>
Real GaugeSampler<D>::elevation(const Vec<D>& x_in) const {
  const Real step = kScanStepPerDp * model_.opt.dp;
  const Real z_lo = domain_.lo[D - 1];
  const Real z_hi = domain_.hi[D - 1];
  Vec<D> x = x_in;
  auto fraction_at = [&](Real z) {
    x[D - 1] = z;
    return fluid_fraction(x);
  };
  bool wet = false;
  Real z_wet = z_lo;
  const long n = static_cast<long>(std::ceil((z_hi - z_lo) / step));
  for (long k = 0; k <= n; ++k) {
    const Real z = std::min(z_hi, z_lo + static_cast<Real>(k) * step);
    const bool above = fraction_at(z) >= kSurfaceFraction;
    if (!wet) {
      wet = above;
      z_wet = z;
      continue;
    }
    if (above) {
      z_wet = z;
      continue;
    }
    // S(z_wet) >= 1/2 > S(z): bisect.
    Real a = z_wet, b = z;
    const Real tol = kBisectionTolerancePerDp * model_.opt.dp;
    while (b - a > tol) {
      const Real m = 0.5 * (a + b);
      (fraction_at(m) >= kSurfaceFraction ? a : b) = m;
    }
    return 0.5 * (a + b);
  }
  return wet ? z_hi : std::numeric_limits<Real>::quiet_NaN();
}

// --- recorder ------------------------------------------------------------------------------

template class GaugeSampler<2>;
template class GaugeSampler<3>;

}  // namespace kelp::sph
