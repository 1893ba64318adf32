// SPS turbulence (sph/sps.hpp): the SPH velocity gradient and SPS stress of a linear shear
// against the analytical values, momentum conservation of the SPS force, independence of the
// thread count, the reused neighbour list against a fresh one, and the energy balance of a
// decaying periodic shear wave.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "cases.hpp"
#include "sph/geometry.hpp"
#include "sph/simulation.hpp"
#include "sph/sps.hpp"

namespace kelp::sph {
namespace {

constexpr Real kPi = 3.14159265358979323846;

// Lattice moment m_zz = sum_j V_j (z_j - z_i) dW/dz_i over all particles of p (brute force,
// from the kernel alone): the factor by which the SPH gradient of a linear field along the last
// axis differs from the exact one at particle i (by the lattice's symmetry the other moments
// vanish, so grad of v = gamma z e_x is exactly gamma m_zz in the xz component).
template <int D>
Real lattice_moment_zz(const ParticleSet<D>& p, const KernelFunction<D>& kernel, std::size_t i) {
  Real m = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    const Vec<D> d = p.pos[i] - p.pos[j];
    const Real r = d.norm();
    if (r >= kernel.support())
      continue;
    m += p.mass[j] / p.rho[j] * (-d[D - 1]) * kernel.grad_factor(r) * d[D - 1];
  }
  return m;
}

// A lattice block of fluid with the linear shear v = (gamma z, 0[, 0]); with `boundary_below`,
// the particles under z_wall are MovingBoundary particles carrying the same field (boundaries
// enter the fluid's velocity gradient as neighbours, and have tau = 0).
template <int D>
void check_linear_shear(int n_side, bool boundary_below) {
  FluidOptions<D> opt;
  opt.dp = 0.01;
  opt.c0 = 10.0;
  opt.gravity = Vec<D>::Zero();
  opt.turbulence = Turbulence::Sps;
  const FluidModel<D> model = make_fluid_model(opt);
  const Real side = n_side * opt.dp, gamma = 3.0;  // [1/s]
  ParticleSet<D> p;
  add_box<D>(p, ParticleKind::Fluid, {Vec<D>::Zero(), Vec<D>::Constant(side)}, opt.dp, opt.rho0);
  const Real z_wall = 0.5 * side;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vel[i] = Vec<D>::Zero();
    p.vel[i][0] = gamma * p.pos[i][D - 1];
    if (boundary_below && p.pos[i][D - 1] < z_wall)
      p.kind[i] = ParticleKind::MovingBoundary;
  }
  Domain<D> dom;
  dom.lo = Vec<D>::Constant(-opt.dp);
  dom.hi = Vec<D>::Constant(side + opt.dp);
  CellGrid<D> grid(dom, 2.0 * model.h, 2);
  grid.build(p.pos);
  SpsFields<D> f;
  compute_sps_stress(p, grid, model, f);

  // Analytical values for v = gamma z e_x: S_xz = gamma/2, |S| = gamma, nu_t = (C_s dp)^2 gamma,
  // tau/rho: xz = 2 nu_t S_xz = (C_s dp)^2 gamma^2, diagonal -(2/3) C_I dp^2 gamma^2 (tr S = 0).
  const Real cs_dp2 = std::pow(kSpsSmagorinsky * opt.dp, 2);
  const Real tau_xz = cs_dp2 * gamma * gamma;
  const Real tau_diag = -(2.0 / 3.0) * kSpsBlin * opt.dp * opt.dp * gamma * gamma;
  // Interior: the full 2h support inside the block (boundary particles count as support).
  const Real margin = 2.0 * model.h;
  std::size_t checked = 0;
  Real worst_identity = 0, worst_lattice = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i])) {
      EXPECT_EQ(f.tau_rho[i].norm(), 0.0) << "boundary particles carry no SPS stress";
      continue;
    }
    bool interior = true;
    for (int a = 0; a < D; ++a)
      interior = interior && p.pos[i][a] > margin && p.pos[i][a] < side - margin;
    if (!interior)
      continue;
    ++checked;
    // (1) The SPH gradient of a linear field is the lattice moment times the exact gradient,
    // to round-off: G_xz = gamma m_zz, every other component zero.
    const Real m_zz = lattice_moment_zz<D>(p, model.kernel, i);
    Tensor<D> expected = Tensor<D>::Zero();
    expected(0, D - 1) = gamma * m_zz;
    worst_identity = std::max(worst_identity, (f.grad_v[i] - expected).norm() / gamma);
    // (2) Against the analytical values; the only error is the lattice moment's |m_zz - 1|
    // (the lattice-sum error of the kernel, <= 9.7e-3 at coefh = 1, test_kernel.cpp): 1 % on
    // S and nu_t, 2 % on tau (quadratic in the gradient).
    const Real lattice = std::abs(m_zz - 1.0);
    worst_lattice = std::max(worst_lattice, lattice);
    EXPECT_LT(lattice, 1e-2);
    EXPECT_NEAR(f.strain[i](0, D - 1), 0.5 * gamma, 0.5 * gamma * 1e-2);
    EXPECT_NEAR(f.strain[i](D - 1, 0), 0.5 * gamma, 0.5 * gamma * 1e-2);
    EXPECT_NEAR(f.strain[i].trace(), 0.0, 1e-12 * gamma);
    EXPECT_NEAR(f.strain_norm[i], gamma, gamma * 1e-2);
    EXPECT_NEAR(f.nu_t[i], cs_dp2 * gamma, cs_dp2 * gamma * 1e-2);
    // nu_t = (C_s dp)^2 |S| and the stress formula, exactly (relative 1e-12) given |S|:
    const Real s = f.strain_norm[i];
    EXPECT_NEAR(f.nu_t[i], cs_dp2 * s, 1e-12 * cs_dp2 * s);
    EXPECT_NEAR(f.tau_rho[i](0, D - 1), cs_dp2 * s * s, 1e-12 * tau_xz);
    for (int a = 0; a < D; ++a) {
      EXPECT_NEAR(f.tau_rho[i](a, a), tau_diag * s * s / (gamma * gamma),
                  1e-12 * std::abs(tau_diag));
      EXPECT_NEAR(f.tau_rho[i](a, a), tau_diag, 2e-2 * std::abs(tau_diag));
    }
    EXPECT_NEAR(f.tau_rho[i](0, D - 1), tau_xz, 2e-2 * tau_xz);
    EXPECT_NEAR(f.tau_rho[i](D - 1, 0), tau_xz, 2e-2 * tau_xz);
  }
  std::printf(
      "%dD linear shear%s: %zu interior particles, max |G - gamma m_zz e_x e_z|/gamma = "
      "%.2g, max |m_zz - 1| = %.2g\n",
      D, boundary_below ? " (boundary below)" : "", checked, worst_identity, worst_lattice);
  EXPECT_GT(checked, 0u);
  EXPECT_LT(worst_identity, 1e-12);

  // A uniform stress has no divergence: sum_j m_j (2 tau/rho^2) grad_i W_ij vanishes by the
  // lattice's symmetry (sum_j grad_i W_ij = 0), to round-off.
  std::vector<Vec<D>> acc(p.size(), Vec<D>::Zero());
  add_sps_acceleration(p, grid, model, f, acc);
  std::size_t acc_checked = 0;
  Real worst_acc = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // 4h from the edges (and from the boundary particles, whose tau = 0): every neighbour has
    // the uniform stress.
    bool interior =
        is_fluid(p.kind[i]) && (!boundary_below || p.pos[i][D - 1] > z_wall + 2 * margin);
    for (int a = 0; a < D; ++a)
      interior = interior && p.pos[i][a] > 2 * margin && p.pos[i][a] < side - 2 * margin;
    if (!interior)
      continue;
    ++acc_checked;
    worst_acc = std::max(worst_acc, acc[i].norm());
  }
  EXPECT_GT(acc_checked, 0u);
  // Scale: one pair term, m tau/rho^2 |grad W| ~ tau_xz / h.
  EXPECT_LT(worst_acc, 1e-10 * tau_xz / model.h);
}

TEST(SphSps, LinearShearGivesTheAnalyticalStress2D) {
  check_linear_shear<2>(30, false);
}

TEST(SphSps, LinearShearGivesTheAnalyticalStress3D) {
  check_linear_shear<3>(16, false);
}

TEST(SphSps, BoundaryParticlesEnterTheVelocityGradient2D) {
  check_linear_shear<2>(30, true);
}

// A disturbed state (jittered lattice, random velocities and densities) in a box, the walls
// MovingBoundary particles.
template <int D>
ParticleSet<D> disturbed_block(Real dp, const Vec<D>& size, Real rho0, Domain<D>& dom) {
  ParticleSet<D> p;
  add_box<D>(p, ParticleKind::Fluid, {Vec<D>::Zero(), size}, dp, rho0);
  add_tank<D>(p, {Vec<D>::Zero(), Vec<D>(size + Vec<D>::Constant(dp))}, dp, rho0, 3);
  for (auto& k : p.kind) {
    if (!is_fluid(k))
      k = ParticleKind::MovingBoundary;
  }
  test::disturb<D>(p, dp, rho0, 11);
  dom.lo = Vec<D>::Constant(-6 * dp);
  dom.hi = size + Vec<D>::Constant(6 * dp);
  return p;
}

// sum_i m_i a_i^SPS over fluid and moving walls, relative to sum_i m_i |a_i^SPS|: every pair
// term enters i and j with opposite signs (grad_i W_ij = -grad_j W_ji exactly, the tensor sum
// is symmetric in i and j), so the sum is zero to round-off (~1e-16 per term).
template <int D>
void check_momentum(const Vec<D>& size, Real dp) {
  FluidOptions<D> opt;
  opt.dp = dp;
  opt.c0 = 10.0;
  opt.turbulence = Turbulence::Sps;
  const FluidModel<D> model = make_fluid_model(opt);
  Domain<D> dom;
  const ParticleSet<D> p = disturbed_block<D>(dp, size, opt.rho0, dom);
  CellGrid<D> grid(dom, 2.0 * model.h, 2);
  grid.build(p.pos);
  SpsFields<D> f;
  compute_sps_stress(p, grid, model, f);
  std::vector<Vec<D>> acc(p.size(), Vec<D>::Zero());
  add_sps_acceleration(p, grid, model, f, acc);
  Vec<D> total = Vec<D>::Zero();
  Real scale = 0, wall = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    total += p.mass[i] * acc[i];
    scale += p.mass[i] * acc[i].norm();
    if (!is_fluid(p.kind[i]))
      wall += p.mass[i] * acc[i].norm();
  }
  const Real imbalance = total.norm() / scale;
  std::printf("%dD SPS force: |sum m a| / sum m |a| = %.3g (walls carry %.1f %% of sum m |a|)\n", D,
              imbalance, 100.0 * wall / scale);
  EXPECT_GT(scale, 0.0);
  EXPECT_GT(wall, 0.0) << "the moving walls must receive the reaction of the SPS stress";
  EXPECT_LT(imbalance, 1e-13);
}

TEST(SphSps, ForceConservesMomentum2D) {
  check_momentum<2>(Vec<2>(0.2, 0.1), 0.01);
}

TEST(SphSps, ForceConservesMomentum3D) {
  check_momentum<3>(Vec<3>(0.12, 0.1, 0.08), 0.02);
}

// Each particle sums its own pairs in the grid's order: 1 and 2 threads give identical bits.
TEST(SphSps, ResultsDoNotDependOnTheThreadCount) {
  FluidOptions<2> opt;
  opt.dp = 0.01;
  opt.c0 = 10.0;
  opt.turbulence = Turbulence::Sps;
  const FluidModel<2> model = make_fluid_model(opt);
  Domain<2> dom;
  const ParticleSet<2> p = disturbed_block<2>(opt.dp, Vec<2>(0.3, 0.2), opt.rho0, dom);
  CellGrid<2> grid(dom, 2.0 * model.h, 2);
  grid.build(p.pos);
  std::vector<Vec<2>> acc[2];
  const int saved = omp_get_max_threads();
  for (int t = 0; t < 2; ++t) {
    omp_set_num_threads(t + 1);
    SpsFields<2> f;
    compute_sps_stress(p, grid, model, f);
    acc[t].assign(p.size(), Vec<2>::Zero());
    add_sps_acceleration(p, grid, model, f, acc[t]);
  }
  omp_set_num_threads(saved);
  for (std::size_t i = 0; i < p.size(); ++i)
    ASSERT_TRUE(acc[0][i] == acc[1][i]) << "slot " << i;
}

// The neighbour list kept in SpsFields between evaluations holds every pair within 2h: along a
// 2D dam break (fast flow, particles reordered by the Simulation), the stress and the SPS
// acceleration from the reused list equal those of a fresh list at every step, to round-off
// (the sums' order is the list's, so not bitwise).
TEST(SphSps, ReusedNeighbourListMatchesAFreshOne) {
  FluidOptions<2> opt;
  opt.viscosity = Viscosity::Laminar;
  opt.turbulence = Turbulence::Sps;
  Simulation<2> sim = test::dam_break(0.25, 0.01, opt);
  const FluidModel<2> model = sim.model();
  SpsFields<2> reused;
  long checked = 0;
  Real worst = 0;
  for (int step = 0; step < 800; ++step) {
    sim.step();
    if (step % 4 != 3)
      continue;  // (compared every 4th step: the reused list must survive the steps between)
    const ParticleSet<2>& p = sim.particles();
    CellGrid<2> grid(sim.domain(), 2.0 * model.h, 2);
    grid.build(p.pos);
    SpsFields<2> fresh;
    compute_sps_stress(p, grid, model, fresh);
    compute_sps_stress(p, grid, model, reused);
    std::vector<Vec<2>> acc_fresh(p.size(), Vec<2>::Zero()), acc_reused = acc_fresh;
    add_sps_acceleration(p, grid, model, fresh, acc_fresh);
    add_sps_acceleration(p, grid, model, reused, acc_reused);
    Real tau_scale = 0, acc_scale = 0, dtau = 0, dacc = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      tau_scale = std::max(tau_scale, fresh.tau_rho[i].norm());
      acc_scale = std::max(acc_scale, acc_fresh[i].norm());
      dtau = std::max(dtau, (fresh.tau_rho[i] - reused.tau_rho[i]).norm());
      dacc = std::max(dacc, (acc_fresh[i] - acc_reused[i]).norm());
    }
    if (acc_scale > 0) {
      worst = std::max({worst, dtau / tau_scale, dacc / acc_scale});
      ++checked;
    }
  }
  std::printf(
      "dam break, 800 steps: SPS list built %ld times; max relative difference reused vs "
      "fresh %.2g\n",
      reused.list_builds, worst);
  EXPECT_EQ(checked, 200);
  EXPECT_GT(reused.list_builds, 1) << "the flow must force rebuilds";
  EXPECT_LT(reused.list_builds, 100) << "the list must be reused";
  EXPECT_LT(worst, 1e-12);
}

// Decaying shear wave u = U sin(k z) in a doubly periodic 2D box (laminar viscosity, no
// gravity). Laminar alone: E(t) = E0 exp(-2 nu k^2 t). SPS adds the dissipation
// P = sum_i m_i (tau_i/rho_i) : S_i (= sum m 2 nu_t S:S for a divergence-free flow); its
// continuum value at t = 0, with |S| = U k |cos k z|, is
//   P0 = M (C_s dp)^2 U^3 k^3 <|cos|^3> = M (C_s dp)^2 U^3 k^3 4/(3 pi).
// Checked: (1) the SPH estimate of P at t = 0 against P0; (2) the energy balance: the extra
// energy lost with SPS, E_laminar(T) - E_sps(T), against the time integral of P over the SPS
// run; (3) the laminar run against exp(-2 nu k^2 t).
struct ShearWaveRun {
  std::vector<Real> time, energy, dissipation;  // [s], [J/m], [W/m] (P of the latest evaluation)
};

Real kinetic_energy(const ParticleSet<2>& p) {
  Real e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * p.vel[i].squaredNorm();
  return e;
}

constexpr Real kWaveLength = 1.0;   // [m] box side = wavelength
constexpr Real kWaveSpeed = 1.0;    // [m/s] amplitude U
constexpr Real kWaveNu = 4.0e-5;    // [m^2/s]
constexpr int kWaveParticles = 32;  // per side

ShearWaveRun run_shear_wave(Turbulence turbulence, Real t_end) {
  FluidOptions<2> opt;
  opt.dp = kWaveLength / kWaveParticles;
  opt.c0 = 10.0 * kWaveSpeed;  // Mach 0.1
  opt.gravity = Vec<2>::Zero();
  opt.viscosity = Viscosity::Laminar;
  opt.nu = kWaveNu;
  opt.turbulence = turbulence;
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(kWaveLength, kWaveLength)}, opt.dp,
             opt.rho0);
  const Real k = 2 * kPi / kWaveLength;
  for (std::size_t i = 0; i < p.size(); ++i)
    p.vel[i] = Vec<2>(kWaveSpeed * std::sin(k * p.pos[i][1]), 0.0);
  Domain<2> dom;
  dom.lo = Vec<2>(0, 0);
  dom.hi = Vec<2>(kWaveLength, kWaveLength);
  dom.periodic = {true, true};
  Simulation<2> sim(std::move(p), opt, dom);
  ShearWaveRun run;
  run.time.push_back(0);
  run.energy.push_back(kinetic_energy(sim.particles()));
  while (sim.time() < t_end) {
    sim.step();
    run.time.push_back(sim.time());
    run.energy.push_back(kinetic_energy(sim.particles()));
    run.dissipation.push_back(
        turbulence == Turbulence::Sps ? sps_dissipation(sim.particles(), sim.sps()) : 0.0);
  }
  return run;
}

TEST(SphSps, ShearWaveEnergyBalance) {
  const Real k = 2 * kPi / kWaveLength, dp = kWaveLength / kWaveParticles;
  const Real mass = 1000.0 * kWaveLength * kWaveLength;  // [kg/m]
  const Real t_end = 0.6;                                // [s]

  // (1) The SPH dissipation at t = 0 against the continuum P0.
  {
    FluidOptions<2> opt;
    opt.dp = dp;
    opt.c0 = 10.0;
    opt.turbulence = Turbulence::Sps;
    const FluidModel<2> model = make_fluid_model(opt);
    ParticleSet<2> p;
    add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(kWaveLength, kWaveLength)}, dp,
               opt.rho0);
    for (std::size_t i = 0; i < p.size(); ++i)
      p.vel[i] = Vec<2>(kWaveSpeed * std::sin(k * p.pos[i][1]), 0.0);
    Domain<2> dom;
    dom.hi = Vec<2>(kWaveLength, kWaveLength);
    dom.periodic = {true, true};
    CellGrid<2> grid(dom, 2.0 * model.h, 2);
    grid.build(p.pos);
    SpsFields<2> f;
    compute_sps_stress(p, grid, model, f);
    // The SPH gradient of sin(k z) on the periodic lattice is exactly phi U k cos(k z_i), with
    // the lattice sum phi = sum_j V_j sin(k zeta_j) (-F_j zeta_j) / k, zeta_j = z_j - z_i (the
    // cos(k zeta) - 1 part cancels by symmetry; phi is the same at every particle): so the
    // SPH dissipation is sum_i m_i (C_s dp)^2 (phi U k |cos k z_i|)^3 to round-off.
    Real phi = 0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      const Vec<2> d = grid.displacement(p.pos[0], p.pos[j]);  // x_0 - x_j
      const Real r = d.norm();
      if (r < model.kernel.support())
        phi += p.mass[j] / p.rho[j] * std::sin(-k * d[1]) * model.kernel.grad_factor(r) * d[1] / k;
    }
    const Real cs_dp2 = std::pow(kSpsSmagorinsky * dp, 2);
    Real p_lattice = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      p_lattice += p.mass[i] * cs_dp2 *
                   std::pow(phi * kWaveSpeed * k * std::abs(std::cos(k * p.pos[i][1])), 3);
    const Real p0 = mass * cs_dp2 * std::pow(kWaveSpeed * k, 3) * 4.0 / (3.0 * kPi);
    const Real p_sph = sps_dissipation(p, f);
    std::printf(
        "shear wave t = 0: SPS dissipation SPH %.6g W/m, lattice prediction %.6g W/m "
        "(phi = %.5f), continuum %.6g W/m (SPH %+.2f %%)\n",
        p_sph, p_lattice, phi, p0, 100.0 * (p_sph / p0 - 1.0));
    EXPECT_NEAR(p_sph / p_lattice, 1.0, 1e-12);
    // Continuum: phi < 1 is the kernel's smoothing of the sine, 1 - phi = O((k h)^2) with
    // k h = 0.28 here; the lattice mean of |cos|^3 equals 4/(3 pi) to < 1e-3 for 32 points
    // per wavelength. Band: 10 %.
    EXPECT_NEAR(p_sph / p0, 1.0, 0.1);
  }

  const ShearWaveRun lam = run_shear_wave(Turbulence::None, t_end);
  const ShearWaveRun sps = run_shear_wave(Turbulence::Sps, t_end);
  const Real e0 = lam.energy.front();
  // Compare at the same time: interpolate E linearly at t_end - both runs land on t >= t_end.
  auto energy_at = [](const ShearWaveRun& r, Real t) {
    for (std::size_t s = 1; s < r.time.size(); ++s) {
      if (r.time[s] >= t) {
        const Real w = (t - r.time[s - 1]) / (r.time[s] - r.time[s - 1]);
        return (1 - w) * r.energy[s - 1] + w * r.energy[s];
      }
    }
    return r.energy.back();
  };
  const Real t_cmp = std::min(lam.time.back(), sps.time.back());
  const Real e_lam = energy_at(lam, t_cmp), e_sps = energy_at(sps, t_cmp);
  // Time integral of P over the SPS run: each step's P is that of its last evaluation
  // (the symplectic mid-step), a midpoint rule.
  Real work = 0;
  for (std::size_t s = 0; s + 1 < sps.time.size() && sps.time[s] < t_cmp; ++s) {
    const Real t1 = std::min(sps.time[s + 1], t_cmp);
    work += sps.dissipation[s] * (t1 - sps.time[s]);
  }
  const Real laminar_exact = e0 * std::exp(-2.0 * kWaveNu * k * k * t_cmp);
  std::printf(
      "shear wave to t = %.4f s: E0 = %.6g J/m, laminar E = %.6g (exact %.6g, %+.3f %% of "
      "the decay), SPS E = %.6g; extra loss %.5g J/m, predicted int P dt = %.5g J/m "
      "(%+.2f %%)\n",
      t_cmp, e0, e_lam, laminar_exact, 100.0 * (e_lam - laminar_exact) / (e0 - laminar_exact),
      e_sps, e_lam - e_sps, work, 100.0 * ((e_lam - e_sps) / work - 1.0));
  EXPECT_LT(e_sps, e_lam) << "SPS must dissipate more than laminar viscosity alone";
  // Energy balance (measured -0.09 %). The difference of the two runs is the SPS work plus the
  // change of the laminar dissipation by the slower SPS flow (its energy is lower by at most
  // 0.6 %, so that change is < 0.6 % of the laminar loss, ~0.3 % of the SPS loss) and energy
  // exchanged with the compressible modes (Mach 0.1): band 2 %.
  EXPECT_NEAR((e_lam - e_sps) / work, 1.0, 0.02);
  // The reference run: laminar decay within 5 % of exp(-2 nu k^2 t) (measured +2.6 %: the
  // Lo & Shao term's own lattice error for a sine with k h = 0.28, as phi above).
  EXPECT_NEAR((e0 - e_lam) / (e0 - laminar_exact), 1.0, 0.05);
}

}  // namespace
}  // namespace kelp::sph
