// FieldSampler: point queries over the cell grid, the corrected velocity gradient and the
// free-surface search (definitions in sph/field_sampler.hpp).
#include "sph/field_sampler.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

namespace kelp::sph {

namespace {

constexpr Real kSurfaceFraction = 0.5;           // S = 1/2 defines the free surface
constexpr Real kScanStepPerDp = 0.25;            // elevation scan step, in dp
constexpr Real kBisectionTolerancePerDp = 1e-6;  // elevation refinement, in dp
constexpr Real kMinRcond = 1e-6;                 // the gradient system counts as singular below

constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();

}  // namespace

template <int D>
FieldSampler<D>::FieldSampler(const KernelFunction<D>& kernel, Real dp, const Domain<D>& domain)
    : kernel_(kernel), dp_(dp), grid_(domain, kernel.support()) {
  if (!(dp > 0))
    throw std::invalid_argument("FieldSampler: dp must be > 0");
}

template <int D>
void FieldSampler<D>::bind(std::vector<Vec<D>> pos, std::vector<Vec<D>> vel, std::vector<Real> vol,
                           std::vector<Real> press) {
  if (vel.size() != pos.size() || vol.size() != pos.size() || press.size() != pos.size())
    throw std::invalid_argument("FieldSampler::bind: " + std::to_string(pos.size()) +
                                " positions but " + std::to_string(vel.size()) + " velocities, " +
                                std::to_string(vol.size()) + " volumes, " +
                                std::to_string(press.size()) + " pressures");
  pos_ = std::move(pos);
  vel_ = std::move(vel);
  vol_ = std::move(vol);
  press_ = std::move(press);
  if (grid_.any_periodic()) {
    for (Vec<D>& x : pos_)
      grid_.wrap(x);
  }
  grid_.build(pos_);
}

template <int D>
template <class F>
void FieldSampler<D>::for_each_near(const Vec<D>& x_in, F&& f) const {
  Vec<D> x = x_in;
  grid_.wrap(x);
  const Real r2max = kernel_.support() * kernel_.support();
  const auto& order = grid_.order();
  grid_.for_each_candidate_run_at(x, [&](std::size_t begin, std::size_t end) {
    for (std::size_t s = begin; s < end; ++s) {
      const std::size_t j = order[s];
      const Vec<D> d = grid_.any_periodic() ? grid_.displacement(x, pos_[j]) : Vec<D>(x - pos_[j]);
      const Real r2 = d.squaredNorm();
      if (r2 < r2max)
        f(j, d, std::sqrt(r2));
    }
  });
}

template <int D>
Real FieldSampler<D>::fluid_fraction(const Vec<D>& x) const {
  Real s = 0;
  for_each_near(x, [&](std::size_t j, const Vec<D>&, Real r) { s += vol_[j] * kernel_.w(r); });
  return s;
}

template <int D>
Vec<D> FieldSampler<D>::velocity(const Vec<D>& x) const {
  Real s = 0;
  Vec<D> v = Vec<D>::Zero();
  for_each_near(x, [&](std::size_t j, const Vec<D>&, Real r) {
    const Real vw = vol_[j] * kernel_.w(r);
    s += vw;
    v += vw * vel_[j];
  });
  if (!(s > 0))
    return Vec<D>::Constant(kNaN);
  return v / s;
}

template <int D>
Real FieldSampler<D>::pressure(const Vec<D>& x) const {
  Real s = 0, p = 0;
  for_each_near(x, [&](std::size_t j, const Vec<D>&, Real r) {
    const Real vw = vol_[j] * kernel_.w(r);
    s += vw;
    p += vw * press_[j];
  });
  if (!(s > 0))
    return kNaN;
  return p / s;
}

template <int D>
typename FieldSampler<D>::Sample FieldSampler<D>::velocity_and_pressure(const Vec<D>& x) const {
  Sample out{Vec<D>::Zero(), 0, 0};
  for_each_near(x, [&](std::size_t j, const Vec<D>&, Real r) {
    const Real vw = vol_[j] * kernel_.w(r);
    out.fluid_fraction += vw;
    out.velocity += vw * vel_[j];
    out.pressure += vw * press_[j];
  });
  if (!(out.fluid_fraction > 0))
    return {Vec<D>::Constant(kNaN), kNaN, 0};
  out.velocity /= out.fluid_fraction;
  out.pressure /= out.fluid_fraction;
  return out;
}

template <int D>
template <int C, class Values>
std::optional<Eigen::Matrix<Real, D + 1, C>> FieldSampler<D>::linear_fit(const Vec<D>& x,
                                                                         Values values) const {
  // Unknowns [a; h G^T] per column, offsets scaled by 1/h so that the system is dimensionless
  // and its condition number means the same at every resolution.
  using Sys = Eigen::Matrix<Real, D + 1, D + 1>;
  using Rhs = Eigen::Matrix<Real, D + 1, C>;
  Sys a = Sys::Zero();
  Rhs rhs = Rhs::Zero();
  const Real inv_h = kernel_.inv_h();
  for_each_near(x, [&](std::size_t j, const Vec<D>& d, Real r) {
    const Real w = vol_[j] * kernel_.w(r);
    const Vec<D> gw = (vol_[j] * kernel_.grad_factor(r) * kernel_.h()) * d;  // h V grad_x W
    const Vec<D> off = -d * inv_h;                                           // (x_j - x) / h
    const Eigen::Matrix<Real, 1, C> v = values(j);
    a(0, 0) += w;
    a.template block<1, D>(0, 1) += w * off.transpose();
    a.template block<D, 1>(1, 0) += gw;
    a.template block<D, D>(1, 1) += gw * off.transpose();
    rhs.row(0) += w * v;
    rhs.template block<D, C>(1, 0) += gw * v;
  });
  if (!(a(0, 0) > 0))
    return std::nullopt;
  const Eigen::PartialPivLU<Sys> lu(a);
  if (!(lu.rcond() > kMinRcond))
    return std::nullopt;
  return Rhs(lu.solve(rhs));
}

template <int D>
typename FieldSampler<D>::Matrix FieldSampler<D>::velocity_gradient(const Vec<D>& x) const {
  const auto sol = linear_fit<D>(x, [&](std::size_t j) { return vel_[j].transpose(); });
  if (!sol)
    return Matrix::Constant(kNaN);
  // Row 0: a^T; rows 1..D: h G^T.
  return sol->template block<D, D>(1, 0).transpose() * kernel_.inv_h();
}

template <int D>
typename FieldSampler<D>::Sample FieldSampler<D>::corrected_velocity_and_pressure(
    const Vec<D>& x) const {
  Sample shepard = velocity_and_pressure(x);
  if (!(shepard.fluid_fraction > 0))
    return shepard;
  const auto sol = linear_fit<D + 1>(x, [&](std::size_t j) {
    Eigen::Matrix<Real, 1, D + 1> v;
    v << vel_[j].transpose(), press_[j];
    return v;
  });
  if (!sol)
    return shepard;
  // Limited to the range of the values summed (a linear fit extrapolates at the edge of the
  // particles, e.g. above a free surface).
  Vec<D> lo = Vec<D>::Constant(std::numeric_limits<Real>::infinity()), hi = -lo;
  Real p_lo = std::numeric_limits<Real>::infinity(), p_hi = -p_lo;
  for_each_near(x, [&](std::size_t j, const Vec<D>&, Real) {
    lo = lo.cwiseMin(vel_[j]);
    hi = hi.cwiseMax(vel_[j]);
    p_lo = std::min(p_lo, press_[j]);
    p_hi = std::max(p_hi, press_[j]);
  });
  const Vec<D> v = sol->template block<1, D>(0, 0).transpose().cwiseMax(lo).cwiseMin(hi);
  return {v, std::clamp((*sol)(0, D), p_lo, p_hi), shepard.fluid_fraction};
}

template <int D>
Eigen::Vector3d FieldSampler<D>::vorticity(const Vec<D>& x) const {
  const Matrix g = velocity_gradient(x);
  if constexpr (D == 3) {
    return {g(2, 1) - g(1, 2), g(0, 2) - g(2, 0), g(1, 0) - g(0, 1)};
  } else {
    return {0.0, g(0, 1) - g(1, 0), 0.0};
  }
}

template <int D>
Real FieldSampler<D>::elevation(const Vec<D>& x_in, SurfaceScan scan) const {
  const Real step = kScanStepPerDp * dp_;
  const Real z_lo = domain().lo[D - 1];
  const Real z_hi = domain().hi[D - 1];
  const Real tol = kBisectionTolerancePerDp * dp_;
  Vec<D> x = x_in;
  auto wet_at = [&](Real z) {
    x[D - 1] = z;
    return fluid_fraction(x) >= kSurfaceFraction;
  };
  // S(lo) >= 1/2 > S(hi): the crossing between them.
  auto bisect = [&](Real lo, Real hi) {
    while (hi - lo > tol) {
      const Real m = 0.5 * (lo + hi);
      (wet_at(m) ? lo : hi) = m;
    }
    return 0.5 * (lo + hi);
  };
  const long n = static_cast<long>(std::ceil((z_hi - z_lo) / step));
  if (scan == SurfaceScan::FromTop) {
    Real z_dry = z_hi;
    for (long k = 0; k <= n; ++k) {
      const Real z = std::max(z_lo, z_hi - static_cast<Real>(k) * step);
      if (wet_at(z))
        return k == 0 ? z_hi : bisect(z, z_dry);
      z_dry = z;
    }
    return kNaN;
  }
  bool wet = false;
  Real z_wet = z_lo;
  for (long k = 0; k <= n; ++k) {
    const Real z = std::min(z_hi, z_lo + static_cast<Real>(k) * step);
    const bool above = wet_at(z);
    if (!wet || above) {
      wet = wet || above;
      z_wet = z;
      continue;
    }
    return bisect(z_wet, z);
  }
  return wet ? z_hi : kNaN;
}

template <int D>
void FieldSampler<D>::shepard_weights(const Vec<D>& x,
                                      std::vector<std::pair<std::size_t, Real>>& out) const {
  out.clear();
  Real s = 0;
  for_each_near(x, [&](std::size_t j, const Vec<D>&, Real r) {
    const Real w = vol_[j] * kernel_.w(r);
    out.emplace_back(j, w);
    s += w;
  });
  if (!(s > 0)) {
    out.clear();
    return;
  }
  for (auto& jw : out)
    jw.second /= s;
}

template class FieldSampler<2>;
template class FieldSampler<3>;

}  // namespace kelp::sph
