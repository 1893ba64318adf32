// Stability guards and the text of their diagnoses.
#include "sph/guards.hpp"

#include <cmath>
#include <sstream>

namespace kelp::sph {

namespace {
std::string compose(const Diagnosis& d) {
  std::ostringstream s;
  s.precision(6);
  s << "SPH step " << d.step << " at t = " << d.time << " s failed: " << d.what;
  if (d.particle_id >= 0) {
    s << "; particle id " << d.particle_id << " (" << d.particle_kind << ") at (";
    for (std::size_t k = 0; k < d.position.size(); ++k)
      s << (k ? ", " : "") << d.position[k];
    s << ") m";
  }
  if (!d.detail.empty())
    s << "; " << d.detail;
  s << "; " << (d.dt_previous ? "previous step's dt = " : "dt = ") << d.dt << " s limited by "
    << d.dt_limit;
  return s.str();
}

template <int D>
Diagnosis make(const ParticleSet<D>& p, std::size_t slot, const StepContext& ctx,
               std::string what) {
  Diagnosis d;
  d.what = std::move(what);
  if (slot < p.size()) {
    d.particle_id = p.id[slot];
    d.particle_kind = to_string(p.kind[slot]);
    for (int k = 0; k < D; ++k)
      d.position.push_back(p.pos[slot][k]);
  }
  d.time = ctx.time;
  d.step = ctx.step;
  d.dt_previous = ctx.dt_previous;
  if (ctx.dt) {
    d.dt = ctx.dt->dt;
    d.dt_limit = to_string(ctx.dt->limit);
  } else {
    d.dt_limit = "(no step taken yet)";
  }
  return d;
}

template <int D>
bool finite(const Vec<D>& v) {
  return v.allFinite();
}
}  // namespace

SphError::SphError(Diagnosis d) : std::runtime_error(compose(d)), diag_(std::move(d)) {}

namespace {

// The first slot in [0, n) for which bad(i) holds, or n: a parallel scan (the diagnosis
// itself then runs serially from that slot, so its message is the serial scan's).
template <typename Bad>
std::size_t first_bad(std::size_t n, Bad bad) {
  const auto ns = static_cast<std::ptrdiff_t>(n);
  std::ptrdiff_t first = ns;
#pragma omp parallel for schedule(static) reduction(min : first)
  for (std::ptrdiff_t i = 0; i < ns; ++i) {
    if (i < first && bad(static_cast<std::size_t>(i)))
      first = i;
  }
  return static_cast<std::size_t>(first);
}

}  // namespace

template <int D>
void check_rates(const ParticleSet<D>& p, const Rates<D>& r, const StepContext& ctx) {
  const std::size_t from = first_bad(
      p.size(), [&](std::size_t i) { return !finite<D>(r.acc[i]) || !std::isfinite(r.drho[i]); });
  for (std::size_t i = from; i < p.size(); ++i) {
    if (!finite<D>(r.acc[i]) || !std::isfinite(r.drho[i])) {
      // A non-finite state spreads to every neighbour's rates: name its source if there is one.
      for (std::size_t k = 0; k < p.size(); ++k) {
        const char* bad = !finite<D>(p.pos[k])       ? "non-finite position"
                          : !finite<D>(p.vel[k])     ? "non-finite velocity"
                          : !std::isfinite(p.rho[k]) ? "non-finite density"
                                                     : nullptr;
        if (bad) {
          Diagnosis d = make(p, k, ctx, bad);
          std::ostringstream s;
          s << "found while evaluating the rates; |v| = " << p.vel[k].norm()
            << " m/s, rho = " << p.rho[k] << " kg/m^3";
          d.detail = s.str();
          throw SphError(d);
        }
      }
      Diagnosis d = make(p, i, ctx, "non-finite acceleration or density rate");
      std::ostringstream s;
      s << "|a| = " << r.acc[i].norm() << " m/s^2, drho/dt = " << r.drho[i]
        << " kg/m^3/s, rho = " << p.rho[i] << " kg/m^3, p = " << r.press[i] << " Pa";
      d.detail = s.str();
      throw SphError(d);
    }
  }
}

template <int D>
void check_dt(const ParticleSet<D>& p, const Rates<D>& r, const FluidModel<D>& m,
              const StepContext& ctx) {
  const DtChoice& c = *ctx.dt;
  if (std::isfinite(c.dt) && c.dt >= m.dt_floor)
    return;
  Diagnosis d = make(p, c.slot, ctx, "time step below its floor");
  std::ostringstream s;
  s << "dt = " << c.dt << " s < floor " << m.dt_floor << " s (dt_force = " << c.dt_force
    << " s, dt_cv = " << c.dt_cv << " s); limiting particle |a| = " << r.acc[c.slot].norm()
    << " m/s^2, rho = " << p.rho[c.slot] << " kg/m^3";
  d.detail = s.str();
  throw SphError(d);
}

template <int D>
void check_state(const ParticleSet<D>& p, const Domain<D>& domain, const StepContext& ctx) {
  const std::size_t from = first_bad(p.size(), [&](std::size_t i) {
    if (!finite<D>(p.pos[i]) || !finite<D>(p.vel[i]) || !std::isfinite(p.rho[i]) || !(p.rho[i] > 0))
      return true;
    for (int k = 0; k < D; ++k) {
      if (!domain.periodic[k] && (p.pos[i][k] < domain.lo[k] || p.pos[i][k] > domain.hi[k]))
        return true;
    }
    return false;
  });
  for (std::size_t i = from; i < p.size(); ++i) {
    const char* bad = nullptr;
    if (!finite<D>(p.pos[i])) {
      bad = "non-finite position";
    } else if (!finite<D>(p.vel[i])) {
      bad = "non-finite velocity";
    } else if (!std::isfinite(p.rho[i]) || !(p.rho[i] > 0)) {
      bad = "non-finite or non-positive density";
    }
    if (bad) {
      Diagnosis d = make(p, i, ctx, bad);
      std::ostringstream s;
      s << "|v| = " << p.vel[i].norm() << " m/s, rho = " << p.rho[i] << " kg/m^3";
      d.detail = s.str();
      throw SphError(d);
    }
    for (int k = 0; k < D; ++k) {
      if (domain.periodic[k])
        continue;
      if (p.pos[i][k] < domain.lo[k] || p.pos[i][k] > domain.hi[k]) {
        Diagnosis d = make(p, i, ctx, "particle left the domain");
        std::ostringstream s;
        s << "axis " << k << ": " << p.pos[i][k] << " m outside [" << domain.lo[k] << ", "
          << domain.hi[k] << "] m, velocity (";
        for (int q = 0; q < D; ++q)
          s << (q ? ", " : "") << p.vel[i][q];
        s << ") m/s";
        d.detail = s.str();
        throw SphError(d);
      }
    }
  }
}

template <int D>
void throw_outflow_limit(const ParticleSet<D>& p, std::size_t slot, const StepContext& ctx,
                         const std::string& detail) {
  Diagnosis d = make(p, slot, ctx, "removed fluid mass above the limit");
  d.detail = detail;
  throw SphError(d);
}

template void throw_outflow_limit<2>(const ParticleSet<2>&, std::size_t, const StepContext&,
                                     const std::string&);
template void throw_outflow_limit<3>(const ParticleSet<3>&, std::size_t, const StepContext&,
                                     const std::string&);
template void check_rates<2>(const ParticleSet<2>&, const Rates<2>&, const StepContext&);
template void check_rates<3>(const ParticleSet<3>&, const Rates<3>&, const StepContext&);
template void check_dt<2>(const ParticleSet<2>&, const Rates<2>&, const FluidModel<2>&,
                          const StepContext&);
template void check_dt<3>(const ParticleSet<3>&, const Rates<3>&, const FluidModel<3>&,
                          const StepContext&);
template void check_state<2>(const ParticleSet<2>&, const Domain<2>&, const StepContext&);
template void check_state<3>(const ParticleSet<3>&, const Domain<3>&, const StepContext&);

}  // namespace kelp::sph
