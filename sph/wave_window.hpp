// The wave window (docs/WAVES.md, "Wave window"): a short fluid domain along x that carries a
// target wave without a paddle, a ramp or a beach. The fluid starts from the target's own
// field (particles under eta(x, t0), its velocity, hydrostatic-plus-dynamic density) and a
// relaxation zone at each end blends the fluid's velocity (optionally its density) towards the
// target after every step, with the weight of Jacobsen et al. (2012, waves2Foam):
//   w(xi) = (exp(xi^3.5) - 1) / (exp(1) - 1),  xi = 0 at the zone's inner edge, 1 at the end,
//   v += (1 - exp(-rate dt w)) (v_target - v),
// the rate form making the blend independent of dt (Jacobsen blends once per step). As in
// DualSPHysics' relaxation zones (Altomare et al. 2017, Coastal Eng. 127) no particle is created
// or removed. The target is a WindowTarget (sph/window_target.hpp): a Stokes wave (WindowWave,
// here) or a coarser run's recorded field.
#pragma once

#include <memory>
#include <utility>

#include "hydro/wave_theory.hpp"
#include "hydro/wavemaker.hpp"
#include "sph/model.hpp"
#include "sph/simulation.hpp"
#include "sph/window_target.hpp"

namespace kelp::sph {

// The target wave of a window: a hydro::StokesWave, to first (linear) or second order. z is
// measured up from the bed, as in hydro/wave_theory.hpp.
enum class WindowWaveOrder { Linear, Second };

// The pistons follow the linear flux Q1 = (a omega / k) cos theta (the depth integral of u1
// from the bed to the still level), so X(t) = a / (k h) (sin theta(x_face, 0) - sin
// theta(x_face, t)); following the second-order flux as well radiates a free second harmonic
// (docs/WAVES.md).
class WindowWave : public WindowTarget {
 public:
  WindowWave(const hydro::StokesWave& wave, WindowWaveOrder order) : wave_(wave), order_(order) {}
  const hydro::StokesWave& stokes() const { return wave_; }
  WindowWaveOrder order() const { return order_; }

  double depth() const override { return wave_.depth(); }
  double eta(double x, double t) const override;
  double u(double x, double z, double t) const override;
  double w(double x, double z, double t) const override;
  // Pressure [Pa]: hydrostatic below the still level plus the linear dynamic part
  // rho g eta1 cosh(kz) / cosh(kh) (z clipped to h above the still level; the second-order
  // pressure terms are not included), never below 0.
  double pressure(double x, double z, double t, double rho0, double g) const override;
  double piston_flux(double x, double t) const override;
  double piston_volume(double x, double t) const override;
  std::pair<double, double> piston_travel(double x) const override;
  // Over one wavelength at t = 0 (the wave is periodic).
  double highest_crest(double x0, double x1) const override;
  double u_amplitude(double /*x*/, double z) const override { return wave_.u_amplitude(z); }
  const hydro::StokesWave* stokes_wave() const override { return &wave_; }

 private:
  hydro::StokesWave wave_;
  WindowWaveOrder order_;
};

// A piston end of a window (ends="pistons"): a wall at rest at x_face that moves along x so
// that the volume flux through it is the target's piston flux: U(t) = Q(x_face, t) / h,
// X(t) = integral of U from 0 to t, X(0) = 0, no ramp. The window's volume then follows the
// target's; the relaxation zone next to it turns the piston's uniform velocity into the
// target's profile.
class WindowPistonMotion : public hydro::PaddleMotion {
 public:
  WindowPistonMotion(std::shared_ptr<const WindowTarget> target, double x_face)
      : target_(std::move(target)), x_face_(x_face) {}
  double displacement(double t) const override;
  double velocity(double t) const override;
  double target_elevation(double x, double t) const override { return target_->eta(x, t); }
  // The lowest and highest X over the target's time span [m].
  std::pair<double, double> travel() const;

 private:
  std::shared_ptr<const WindowTarget> target_;
  double x_face_;
};

// Where the zones lie and how hard they pull, in solver coordinates (x = axis 0, z = last).
struct RelaxationZonesSpec {
  Real start = 0, end = 1;  // [m] the window's fluid x range (the end walls' inner faces)
  Real zone = 0.1;          // [m] length of each zone, measured inwards from start and end
  Real rate = 500;          // [1/s] relaxation rate at full weight (w = 1)
  bool density = false;     // also relax the density towards the target's pressure
  bool periodic = false;    // ends periodic in x: the two zones meet across the seam
  Real bed = 0;             // [m] z of the bed
};

template <int D>
class RelaxationZones : public StepModifier<D> {
 public:
  // Throws std::invalid_argument for zone <= 0, 2 zone >= end - start or rate < 0.
  RelaxationZones(const RelaxationZonesSpec& spec, std::shared_ptr<const WindowTarget> target,
                  const TaitEos& eos, Real g);

  // Jacobsen's weight w in [0, 1] at x (0 outside the zones).
  Real weight(Real x) const;
  void after_step(Real t_new, Real dt, ParticleSet<D>& p) override;
  const RelaxationZonesSpec& spec() const { return spec_; }

 private:
  RelaxationZonesSpec spec_;
  std::shared_ptr<const WindowTarget> target_;
  TaitEos eos_;
  Real g_;
};

// Jacobsen et al. (2012)'s relaxation weight, xi in [0, 1].
Real jacobsen_weight(Real xi);

}  // namespace kelp::sph
