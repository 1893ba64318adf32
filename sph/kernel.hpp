// Smoothing kernels (Wendland C2 and cubic spline), support 2h, normalised in 2D and 3D.
#pragma once

#include <cmath>
#include <stdexcept>

#include "sph/types.hpp"

namespace kelp::sph {

// Smoothing length from the particle spacing: h = coefh * sqrt(D) * dp (DualSPHysics).
template <int D>
Real smoothing_length(Real coefh, Real dp) {
  return coefh * std::sqrt(static_cast<Real>(D)) * dp;
}

// W(r) with compact support r < 2h, q = r/h.
//   Wendland C2: W = a (1 - q/2)^4 (2q + 1),  a = 7/(4 pi h^2) [2D], 21/(16 pi h^3) [3D]
//   cubic spline: W = a (1 - 1.5 q^2 + 0.75 q^3) for q < 1, a/4 (2 - q)^3 for 1 <= q < 2,
//                 a = 10/(7 pi h^2) [2D], 1/(pi h^3) [3D]
// grad_factor(r) = (dW/dr)/r, so that grad_i W(x_i - x_j) = grad_factor(r) * (x_i - x_j);
// it is finite at r = 0 for both kernels.
template <int D>
class KernelFunction {
  static_assert(D == 2 || D == 3, "SPH is 2D or 3D");

 public:
  KernelFunction(Kernel type, Real h) : type_(type), h_(h) {
    if (!(h > 0))
      throw std::invalid_argument("KernelFunction: h must be > 0");
    const Real pi = 3.14159265358979323846;
    const Real hd = D == 2 ? h * h : h * h * h;
    if (type == Kernel::Wendland) {
      alpha_ = (D == 2 ? 7.0 / (4.0 * pi) : 21.0 / (16.0 * pi)) / hd;
    } else {
      alpha_ = (D == 2 ? 10.0 / (7.0 * pi) : 1.0 / pi) / hd;
    }
    inv_h_ = 1.0 / h;
    inv_h2_ = inv_h_ * inv_h_;
  }

  Kernel type() const { return type_; }
  Real h() const { return h_; }
  Real support() const { return 2.0 * h_; }
  Real alpha() const { return alpha_; }  // normalisation a_D (includes 1/h^D)
  Real inv_h() const { return inv_h_; }

  Real w(Real r) const {
    const Real q = r * inv_h_;
    if (q >= 2.0)
      return 0.0;
    if (type_ == Kernel::Wendland) {
      const Real a = 1.0 - 0.5 * q;
      return alpha_ * a * a * a * a * (2.0 * q + 1.0);
    }
    if (q < 1.0)
      return alpha_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const Real b = 2.0 - q;
    return 0.25 * alpha_ * b * b * b;
  }

  Real grad_factor(Real r) const {
    const Real q = r * inv_h_;
    if (q >= 2.0)
      return 0.0;
    if (type_ == Kernel::Wendland) {
      const Real a = 1.0 - 0.5 * q;
      return -5.0 * alpha_ * a * a * a * inv_h2_;
    }
    if (q < 1.0)
      return alpha_ * (-3.0 + 2.25 * q) * inv_h2_;
    const Real b = 2.0 - q;
    return -0.75 * alpha_ * b * b * inv_h2_ / q;
  }

 private:
  Kernel type_;
  Real h_;
  Real alpha_ = 0;
  Real inv_h_ = 0;
  Real inv_h2_ = 0;
};

}  // namespace kelp::sph
