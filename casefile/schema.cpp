// The case-file schema table and the text helpers that quote it (allowed values, rules,
// "did you mean"). Defaults of optional attributes come from the CaseSpec/RodSpec structs.
#include "casefile/schema.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "casefile/canopy_layout.hpp"
#include "casefile/case_spec.hpp"
#include "sph/model.hpp"
#include "sph/scene.hpp"

namespace kelp::casefile {

namespace {

Range greater_than(double v) {
  Range r;
  r.has_min = true;
  r.min = v;
  r.min_open = true;
  return r;
}

Range at_least(double v) {
  Range r;
  r.has_min = true;
  r.min = v;
  return r;
}

Range between(double lo, bool lo_open, double hi, bool hi_open) {
  Range r;
  r.has_min = true;
  r.min = lo;
  r.min_open = lo_open;
  r.has_max = true;
  r.max = hi;
  r.max_open = hi_open;
  return r;
}

AttrDef real(std::string name, std::string unit, Range range, std::string doc) {
  AttrDef a;
  a.name = std::move(name);
  a.type = AttrType::Real;
  a.unit = std::move(unit);
  a.range = range;
  a.doc = std::move(doc);
  return a;
}

AttrDef integer(std::string name, Range range, std::string doc) {
  AttrDef a;
  a.name = std::move(name);
  a.type = AttrType::Integer;
  a.range = range;
  a.doc = std::move(doc);
  return a;
}

AttrDef vector3(std::string name, std::string unit, bool unit_vector, std::string doc) {
  AttrDef a;
  a.name = std::move(name);
  a.type = AttrType::Vector3;
  a.unit = std::move(unit);
  a.nonzero = unit_vector;
  a.normalise = unit_vector;
  a.doc = std::move(doc);
  return a;
}

AttrDef vector2(std::string name, std::string unit, std::string doc) {
  AttrDef a;
  a.name = std::move(name);
  a.type = AttrType::Vector2;
  a.unit = std::move(unit);
  a.doc = std::move(doc);
  return a;
}

AttrDef word(std::string name, std::vector<std::string> words, std::string doc) {
  AttrDef a;
  a.name = std::move(name);
  a.type = AttrType::Word;
  a.words = std::move(words);
  a.doc = std::move(doc);
  return a;
}

AttrDef name_attr(std::string doc) {
  AttrDef a;
  a.name = "name";
  a.type = AttrType::Name;
  a.required = true;
  a.doc = std::move(doc);
  return a;
}

AttrDef text(std::string name, std::string doc) {
  AttrDef a;
  a.name = std::move(name);
  a.type = AttrType::Text;
  a.doc = std::move(doc);
  return a;
}

AttrDef required(AttrDef a) {
  a.required = true;
  return a;
}

AttrDef with_default(AttrDef a, std::string default_text) {
  a.default_text = std::move(default_text);
  return a;
}

std::string format_int(long v) {
  return std::to_string(v);
}

std::string format_vector(const Eigen::Vector3d& v) {
  return format_real(v.x()) + " " + format_real(v.y()) + " " + format_real(v.z());
}

RuleDef rule(RuleDef::Kind kind, std::string a, std::string b, std::string why = "") {
  RuleDef r{kind, std::move(a), std::move(b), "", std::move(why)};
  return r;
}

// Attribute `a` may be given only when the word attribute `b` reads `value`'s word.
template <class E>
RuleDef only_when(std::string a, std::string b, E value) {
  return RuleDef{RuleDef::Kind::OnlyWhenWord, std::move(a), std::move(b), word_of(value), ""};
}

// Attribute `a` must be given when the word attribute `b` reads `value`'s word.
template <class E>
RuleDef required_when(std::string a, std::string b, E value) {
  return RuleDef{RuleDef::Kind::RequiredWhenWord, std::move(a), std::move(b), word_of(value), ""};
}

// A JONSWAP sea's attributes (hs, tp, gamma, seed, components; hydro::JonswapSpec), given only
// when the word attribute `word_attr` reads `value` (`when` opens each doc); with `required`,
// hs and tp are required then.
template <class E>
void add_jonswap_attributes(ElementDef& e, const std::string& when, const char* word_attr, E value,
                            bool required) {
  const hydro::JonswapSpec defaults;
  const std::string needed = required ? "" : " (required)";
  e.attrs.push_back(
      real("hs", "m", greater_than(0.0), when + "significant wave height Hm0" + needed + "."));
  e.attrs.push_back(real("tp", "s", greater_than(0.0), when + "peak period" + needed + "."));
  e.attrs.push_back(
      with_default(real("gamma", "", at_least(1.0), when + "peak enhancement factor."),
                   format_real(defaults.gamma)));
  e.attrs.push_back(with_default(integer("seed", at_least(0), when + "seed of the random phases."),
                                 format_int(static_cast<long>(defaults.seed))));
  e.attrs.push_back(with_default(integer("components", at_least(1), when + "number of components."),
                                 format_int(defaults.components)));
  for (const char* a : {"hs", "tp", "gamma", "seed", "components"})
    e.rules.push_back(only_when(a, word_attr, value));
  if (required) {
    e.rules.push_back(required_when("hs", word_attr, value));
    e.rules.push_back(required_when("tp", word_attr, value));
  }
}

// The Morison coefficients of a sub-resolution stem or a canopy (`when` opens each doc, e.g.
// "model morison: "): the drag law of <hydrodynamics> (C_D = cd, or Luhar & Nepf's of kc)
// and the added-mass coefficient; the rules that tie cd and kc to the drag law.
void add_morison_coefficients(ElementDef& e, const std::string& when,
                              hydro::MorisonParams::DragLaw drag, double cd, double ca) {
  e.attrs.push_back(
      with_default(word("drag", words_of<hydro::MorisonParams::DragLaw>(),
                        when + "the drag coefficient; constant: C_D = cd; luhar_nepf: max(1.95, 10 "
                               "KC^(-1/3)) with KC = kc (absent: steady flow, 1.95), the law of "
                               "<hydrodynamics>."),
                   word_of(drag)));
  e.attrs.push_back(with_default(
      real("cd", "", at_least(0.0), when + "constant drag coefficient C_D."), format_real(cd)));
  e.attrs.push_back(
      real("kc", "", greater_than(0.0),
           when + "drag luhar_nepf: the flow's Keulegan-Carpenter number U_w T / D."));
  e.attrs.push_back(with_default(
      real("ca", "", at_least(0.0),
           when + "added-mass coefficient C_A of a stem (Morison inertia coefficient 1 + C_A)."),
      format_real(ca)));
  e.rules.push_back(only_when("cd", "drag", hydro::MorisonParams::DragLaw::Constant));
  e.rules.push_back(only_when("kc", "drag", hydro::MorisonParams::DragLaw::LuharNepf));
}

AttrDef optional_name(std::string doc) {
  AttrDef a = name_attr(std::move(doc));
  a.required = false;
  return a;
}

// The SPH fluid scene: <fluid> and its children. Defaults come from sph::FluidOptions and the
// scene structs (sph/scene.hpp). To add an element: one ElementDef here (parent "fluid"), one
// field in sph::FluidSceneSpec, one branch in casefile/parser.cpp build_fluid().
void add_fluid_elements(std::vector<ElementDef>& s) {
  using K = RuleDef::Kind;
  const sph::FluidOptions<3> o;
  const sph::TankSpec tank_defaults;
  const sph::BoundaryCylinderSpec cylinder_defaults;

  ElementDef fluid;
  fluid.name = "fluid";
  fluid.parent = "kelp";
  fluid.doc =
      "A weakly-compressible SPH fluid scene (DualSPHysics formulation, docs/SPH.md): the "
      "options here, the <domain>, and the parts built on one particle lattice x = (k + 1/2) "
      "dp: <fluid_box>, <tank>, <boundary_box>, <boundary_cylinder>; <gauge>s and snapshot "
      "<output>. Gravity: the case's <gravity> (absent: none). All vectors are \"x y z\" in "
      "the world frame, z up; a 2D scene (dimension 2) lies in the x-z plane and every vector "
      "must have y = 0.";
  fluid.attrs = {
      required(integer("dimension", between(2, false, 3, false),
                       "2: a plane scene in x-z; 3: a 3D scene.")),
      required(real("dp", "m", greater_than(0.0), "Initial particle spacing.")),
      with_default(word("kernel", words_of<sph::Kernel>(),
                        "Smoothing kernel: Wendland C2, or the cubic spline (with Monaghan's "
                        "tensile correction)."),
                   word_of(o.kernel)),
      with_default(
          real("coefh", "", greater_than(0.0), "Smoothing length h = coefh sqrt(dimension) dp."),
          format_real(o.coefh)),
      with_default(real("rho0", "kg/m^3", greater_than(0.0), "Reference density."),
                   format_real(o.rho0)),
      with_default(real("gamma", "", at_least(1.0), "Tait exponent."), format_real(o.gamma)),
      with_default(real("coefsound", "", greater_than(0.0),
                        "c0 = coefsound sqrt(|g| h_swl) unless c0 is given."),
                   format_real(o.coefsound)),
      real("c0", "m/s", greater_than(0.0), "Reference speed of sound (instead of coefsound)."),
      real("h_swl", "m", greater_than(0.0),
           "Still-water depth for c0. Absent: the height of the fluid at t = 0 (highest minus "
           "lowest fluid particle, plus dp)."),
      with_default(word("viscosity", words_of<sph::Viscosity>(),
                        "artificial: Monaghan's artificial viscosity (alpha); laminar: Lo & "
                        "Shao's laminar viscosity (nu)."),
                   word_of(o.viscosity)),
      with_default(real("alpha", "", at_least(0.0), "Artificial viscosity coefficient."),
                   format_real(o.alpha)),
      with_default(real("nu", "m^2/s", at_least(0.0), "Kinematic viscosity (laminar)."),
                   format_real(o.nu)),
      with_default(word("turbulence", words_of<sph::Turbulence>(),
                        "sps: sub-particle-scale turbulence (Dalrymple & Rogers 2006, "
                        "DualSPHysics' Laminar+SPS): an eddy viscosity (0.12 dp)^2 times the "
                        "strain-rate magnitude and the SPS stress, added to the chosen viscosity "
                        "(usually laminar; docs/SPH.md); none: off."),
                   word_of(o.turbulence)),
      with_default(word("diffusion", words_of<sph::DensityDiffusion>(),
                        "Density diffusion: Fourtakas et al. 2019 (hydrostatic-corrected), "
                        "Molteni & Colagrossi 2009, or none."),
                   word_of(o.diffusion)),
      with_default(real("delta", "", at_least(0.0), "Density diffusion coefficient."),
                   format_real(o.delta)),
      with_default(word("scheme", words_of<sph::TimeScheme>(),
                        "Time integration: symplectic predictor-corrector or Verlet."),
                   word_of(o.scheme)),
      with_default(
          integer("verlet_euler_every", at_least(1), "Verlet: every n-th step is an Euler step."),
          format_int(o.verlet_euler_every)),
      with_default(
          real("cfl", "", between(0.0, true, 1.0, false), "CFL number of the variable time step."),
          format_real(o.cfl)),
      with_default(word("boundary", words_of<sph::BoundaryMethod>(),
                        "Boundary condition: dbc, dynamic boundary particles (Crespo et al. "
                        "2007); mdbc, modified DBC (English et al. 2022): each boundary "
                        "particle takes the first-order corrected density of the fluid at its "
                        "ghost node mirrored across the wall surface of its <tank>, "
                        "<boundary_box> or <boundary_cylinder>, or across the front face of "
                        "the <wavemaker> paddle (docs/SPH.md)."),
                   word_of(o.boundary)),
      with_default(word("deterministic", words_of<bool>(),
                        "true: every particle sums its own pairs in a fixed order, bitwise "
                        "identical for any thread count (about 2x slower); false: each pair "
                        "once from a neighbour list, thread-count independent to round-off."),
                   word_of(o.deterministic)),
      with_default(real("neighbour_skin", "", at_least(0.0),
                        "Skin of the neighbour list as a fraction of 2h (rebuilt when a "
                        "particle has moved half of it); 0: rebuilt every evaluation."),
                   format_real(o.neighbour_skin)),
  };
  fluid.rules = {
      rule(K::AtMostOneOf, "c0", "coefsound", "c0 replaces coefsound sqrt(|g| h_swl)"),
      only_when("alpha", "viscosity", sph::Viscosity::Artificial),
      only_when("nu", "viscosity", sph::Viscosity::Laminar),
      only_when("verlet_euler_every", "scheme", sph::TimeScheme::Verlet),
      rule(K::AtLeastOneChildOf, "fluid_box wave_window", "", "the water"),
      rule(K::ExcludesElement, "", "buoyancy",
           "a stem in the fluid gets its buoyancy from the fluid pressure"),
      rule(K::ExcludesElement, "", "hydrodynamics",
           "a stem in the fluid gets its hydrodynamic forces from the fluid"),
  };
  s.push_back(fluid);

  ElementDef domain;
  domain.name = "domain";
  domain.parent = "fluid";
  domain.occurs = Occurs::RequiredOnce;
  domain.doc =
      "The simulation box. Every particle must start inside it. A fluid particle that leaves it "
      "on a non-periodic axis stops the run with a diagnosis (outflow=\"stop\") or is removed "
      "and counted (outflow=\"remove\"); a boundary particle that leaves it stops the run. "
      "Periodic axes wrap positions into [lo, hi) and need a length that is a whole number of "
      "dp.";
  domain.attrs = {
      required(vector3("lo", "m", false, "Lower corner.")),
      required(vector3("hi", "m", false, "Upper corner.")),
      with_default(word("periodic", words_of<sph::PeriodicAxes>(), "Periodic axes (y only in 3D)."),
                   word_of(sph::PeriodicAxes::None)),
      with_default(word("outflow", words_of<sph::Outflow>(),
                        "A fluid particle outside the domain on a non-periodic axis. stop: the "
                        "run stops with a diagnosis; remove: the particle leaves the simulation "
                        "(as in DualSPHysics) and is counted: the run summary and fluid.h5's "
                        "attributes report the removed particles and mass, fluid.h5 keeps its "
                        "row with the state when it left (docs/OUTPUT.md)."),
                   word_of(o.outflow)),
      with_default(real("max_removed_fraction", "", between(0.0, true, 1.0, false),
                        "outflow=\"remove\": the run stops with a diagnosis once the removed "
                        "mass exceeds this fraction of the initial fluid mass."),
                   format_real(o.max_removed_fraction)),
  };
  domain.rules = {only_when("max_removed_fraction", "outflow", sph::Outflow::Remove)};
  s.push_back(domain);

  ElementDef box;
  box.name = "fluid_box";
  box.parent = "fluid";
  box.occurs = Occurs::ZeroOrMore;
  box.doc =
      "A block of fluid particles: the lattice points strictly inside [lo, hi] (lo and hi on "
      "multiples of dp give (hi - lo)/dp particles per axis), mass rho0 dp^dimension. Fluid "
      "inside a <boundary_cylinder> is removed; fluid that shares lattice points with a wall "
      "or another box is an error. With hydrostatic=\"true\" the density starts at rho0 (1 + "
      "rho0 |g| (surface - z)/B)^(1/gamma), B = c0^2 rho0/gamma, and so do the boundary "
      "particles within 2h of the box's particles.";
  box.attrs = {
      optional_name("Name, used in messages and --set keys (fluid.fluid_box[NAME].lo)."),
      required(vector3("lo", "m", false, "Lower corner.")),
      required(vector3("hi", "m", false, "Upper corner.")),
      with_default(vector3("velocity", "m/s", false, "Initial velocity."), "0 0 0"),
      with_default(word("hydrostatic", words_of<bool>(),
                        "true: hydrostatic initial density below 'surface'; false: rho0."),
                   word_of(true)),
      real("surface", "m", Range{},
           "Height of the free surface of the hydrostatic profile. Absent: hi's z."),
  };
  box.rules = {only_when("surface", "hydrostatic", true)};
  s.push_back(box);

  ElementDef tank;
  tank.name = "tank";
  tank.parent = "fluid";
  tank.occurs = Occurs::ZeroOrMore;
  tank.doc =
      "An open-top tank of fixed boundary particles around the inner region [lo, hi]: 'layers' "
      "layers under lo's z and outside the side walls (x and, in 3D, y), up to hi's z. "
      "Periodic axes get no walls.";
  tank.attrs = {
      optional_name("Name, used in messages and --set keys."),
      required(vector3("lo", "m", false, "Lower corner of the inner (fluid) region.")),
      required(vector3("hi", "m", false, "Upper corner of the inner region (top of the walls).")),
      with_default(integer("layers", between(1, false, 20, false),
                           "Wall thickness in particle layers (DBC needs about 2h/dp)."),
                   format_int(tank_defaults.layers)),
  };
  s.push_back(tank);

  ElementDef bbox;
  bbox.name = "boundary_box";
  bbox.parent = "fluid";
  bbox.occurs = Occurs::ZeroOrMore;
  bbox.doc =
      "A solid block of fixed boundary particles: the lattice points strictly inside [lo, hi] "
      "(obstacles, floors, walls).";
  bbox.attrs = {
      optional_name("Name, used in messages and --set keys."),
      required(vector3("lo", "m", false, "Lower corner.")),
      required(vector3("hi", "m", false, "Upper corner.")),
  };
  s.push_back(bbox);

  ElementDef cyl;
  cyl.name = "boundary_cylinder";
  cyl.parent = "fluid";
  cyl.occurs = Occurs::ZeroOrMore;
  cyl.doc =
      "A cylinder of fixed boundary particles (e.g. a rigid stem): rings of spacing about dp on "
      "the radii radius - (k + 1/2) dp, k < layers (down to the axis when filled), stacked "
      "every dp along the axis from 'base' over 'length'. In 2D it is a circle in the x-z "
      "plane (centre 'base'; no length; axis absent or \"0 1 0\"). Fluid particles closer "
      "than radius + dp/2 to the axis are removed.";
  cyl.attrs = {
      optional_name("Name, used in messages and --set keys."),
      required(vector3("base", "m", false, "Centre of the base (2D: the centre).")),
      vector3("axis", "", true, "Axis direction (3D; absent: \"0 0 1\"), normalised on parse."),
      required(real("radius", "m", greater_than(0.0), "Outer radius; at least dp.")),
      real("length", "m", greater_than(0.0), "Length along the axis; required in 3D."),
      with_default(
          word("filled", words_of<bool>(), "true: rings down to the axis; false: 'layers' rings."),
          word_of(cylinder_defaults.filled)),
      with_default(integer("layers", between(1, false, 20, false), "Rings of a hollow cylinder."),
                   format_int(cylinder_defaults.layers)),
  };
  s.push_back(cyl);

  ElementDef gauge;
  gauge.name = "gauge";
  gauge.parent = "fluid";
  gauge.occurs = Occurs::ZeroOrMore;
  gauge.doc =
      "A point gauge written to gauge_<name>.csv during the run (definitions: docs/SPH.md, "
      "Gauges): velocity or pressure by Shepard-normalised kernel interpolation over the fluid "
      "particles at 'point', or the free-surface elevation on the vertical line through "
      "'point' (its z is not used): the first upward crossing of the fluid fraction "
      "sum V_j W = 1/2.";
  gauge.attrs = {
      name_attr("Gauge name, unique among gauges; used in the CSV file name."),
      required(word("quantity", words_of<sph::GaugeQuantity>(),
                    "velocity [m/s], pressure [Pa] or elevation (absolute z of the free "
                    "surface) [m].")),
      required(vector3("point", "m", false, "Gauge position.")),
      with_default(real("interval", "s", at_least(0.0),
                        "Time between samples (the first step at or after each multiple); 0: "
                        "every time step."),
                   "0"),
  };
  gauge.rules = {rule(K::UniqueAmongSiblings, "name", "")};
  s.push_back(gauge);

  ElementDef nest;
  nest.name = "nesting_record";
  nest.parent = "fluid";
  nest.occurs = Occurs::ZeroOrMore;
  nest.doc =
      "A nesting record written to <name>.h5 during the run (docs/WAVES.md, \"Nested "
      "windows\"; layout: docs/OUTPUT.md): every 'interval' seconds the free-surface elevation "
      "(as an elevation gauge reads it) of columns from 'start' to 'end' and the velocity (u, w) "
      "at levels from the bed (the lo z of the first <tank>) to its top, both "
      "'spacing' apart, NaN above the water. A finer <wave_window source=\"record\"> follows "
      "it: a one-way nested window.";
  nest.attrs = {
      name_attr("Record name, unique among records; the file is <name>.h5."),
      required(real("start", "m", Range{}, "x of the first column.")),
      required(real("end", "m", Range{}, "x of the last column (> start).")),
      required(real("spacing", "m", greater_than(0.0),
                    "Distance between columns and between levels (e.g. the finer window's dp "
                    "or dp/2 of this run).")),
      real("y", "m", Range{}, "3D: y of the recorded plane. Absent: the domain's middle."),
      required(real("interval", "s", greater_than(0.0),
                    "Time between samples (the first step at or after each multiple); T/100 "
                    "or less keeps the linear interpolation in time within 0.05 %.")),
  };
  nest.rules = {rule(K::UniqueAmongSiblings, "name", ""), rule(K::Less, "start", "end")};
  s.push_back(nest);

  ElementDef out;
  out.name = "output";
  out.parent = "fluid";
  out.doc =
      "Particle snapshots in fluid.h5 with the ParaView index fluid.xmf (docs/OUTPUT.md). "
      "Absent: every particle at the <run> output_interval.";
  out.attrs = {
      real("interval", "s", greater_than(0.0),
           "Time between snapshots. Absent: the <run> output_interval."),
      with_default(word("particles", words_of<sph::SnapshotParticles>(),
                        "all: fluid and boundary particles; fluid: fluid particles only."),
                   word_of(sph::SnapshotParticles::All)),
  };
  s.push_back(out);

  // The numerical wave flume (docs/WAVES.md). Not named `waves`: <hydrodynamics> has that child.
  const sph::WavemakerSceneSpec wave_defaults;
  const hydro::JonswapSpec jonswap_defaults;
  ElementDef wm;
  wm.name = "wavemaker";
  wm.parent = "fluid";
  wm.doc =
      "A piston wavemaker (docs/WAVES.md): a paddle of 'layers' layers of moving boundary "
      "particles behind the face at 'x', across the <tank> whose inner x range holds x (its "
      "full inner width, from its bed to the top of its walls), moved rigidly along x by "
      "X(t). wave=\"regular\": X = r (S0/2) sin wt + r^2 X2(t), S0 = H / m1 with Biesel's "
      "transfer m1 = 2 sinh^2 kh / (sinh kh cosh kh + kh), X2(t) = X2s sin 2wt + X2c cos 2wt the "
      "second-order term of theory 'second_order' (order 2 only); wave=\"jonswap\": a seeded "
      "JONSWAP sea, each component by its own Biesel "
      "transfer (1st order). r: a half-cosine ramp over ramp_periods (peak) periods. The tank "
      "must leave room behind the paddle for its largest excursion. The paddle motion and the "
      "fluid's force on it are written to paddle.csv. Ursell-number and breaking (Miche) "
      "warnings are printed by kelp info and kelp run. With boundary=\"mdbc\" the paddle's "
      "particles within 2h of its face mirror across the face (ghost offsets that move with "
      "the paddle), and the tank's bed under the paddle mirrors through the face's lower edge "
      "(updated as the paddle moves; the fluid would otherwise slip under the paddle). With "
      "either boundary the bed there carries part of the thrust near the edge: the paddle.csv "
      "force is that on the paddle's particles alone (at rest 2.3-2.4 % below rho g h^2/2 at "
      "h/dp = 20; docs/WAVES.md).";
  wm.attrs = {
      with_default(word("type", {"piston"}, "Paddle type."), "piston"),
      with_default(word("wave", words_of<sph::WaveKind>(),
                        "regular: a Stokes wave of height 'height' and period 'period'; jonswap: "
                        "an irregular sea of spectrum hs, tp, gamma."),
                   word_of(sph::WavemakerSceneSpec{}.wave)),
      with_default(integer("order", between(1, false, 2, false),
                           "Regular waves: 1, Biesel only; 2, with the second-order paddle "
                           "term of theory 'second_order' (no spurious free second harmonic)."),
                   "2"),
      with_default(word("second_order", words_of<hydro::SecondOrderTheory>(),
                        "Regular waves of order 2: the paddle term's theory. complete: the "
                        "complete second-order wavemaker theory with the evanescent modes "
                        "(Schaffer 1996, for one frequency); madsen: its long-wave limit "
                        "(Madsen 1971), 2.9 times too small a term at kh = 0.96, which leaves "
                        "a free second harmonic beating along the flume (docs/WAVES.md)."),
                   word_of(sph::WavemakerSceneSpec{}.second_order)),
      real("height", "m", greater_than(0.0), "Regular waves: wave height H (required)."),
      real("period", "s", greater_than(0.0), "Regular waves: wave period T (required)."),
      real("depth", "m", greater_than(0.0),
           "Water depth at the paddle for the transfer function. Absent: the <fluid> h_swl."),
      with_default(real("ramp_periods", "", at_least(0.0),
                        "Ramp-up time in wave periods (jonswap: peak periods)."),
                   format_real(wave_defaults.ramp_periods)),
      required(real("x", "m", Range{}, "Rest position of the paddle face (the fluid side).")),
      with_default(
          integer("layers", between(1, false, 20, false), "Paddle thickness in particle layers."),
          format_int(wave_defaults.layers)),
      with_default(real("record_interval", "s", at_least(0.0),
                        "Time between paddle.csv samples; 0: every step."),
                   format_real(wave_defaults.record_interval)),
      with_default(
          word("absorption", words_of<sph::PaddleAbsorption>(),
               "active: active wave absorption at the paddle (AWAS type, linear long-wave "
               "theory): the paddle velocity gets -sqrt(g/h) (eta - eta_target), eta read by an "
               "elevation gauge absorption_offset in front of the moving face (docs/WAVES.md)."),
          word_of(sph::PaddleAbsorption::None)),
      real("absorption_offset", "m", greater_than(0.0),
           "Distance of the absorption gauge in front of the paddle face. Absent: 2h + dp "
           "(elevation gauges read low within 2h of a wall)."),
      with_default(real("absorption_drift_time", "s", greater_than(0.0),
                        "Relaxation time of the absorption's correction displacement (keeps "
                        "the paddle from drifting)."),
                   format_real(wave_defaults.absorption_drift_time)),
  };
  wm.rules = {
      only_when("absorption_offset", "absorption", sph::PaddleAbsorption::Active),
      only_when("absorption_drift_time", "absorption", sph::PaddleAbsorption::Active),
      only_when("order", "wave", sph::WaveKind::Regular),
      only_when("second_order", "wave", sph::WaveKind::Regular),
      only_when("height", "wave", sph::WaveKind::Regular),
      only_when("period", "wave", sph::WaveKind::Regular),
  };
  add_jonswap_attributes(wm, "JONSWAP: ", "wave", sph::WaveKind::Jonswap, false);
  s.push_back(wm);

  const sph::DampingZoneSceneSpec damping_defaults;
  ElementDef dz;
  dz.name = "damping_zone";
  dz.parent = "fluid";
  dz.occurs = Occurs::ZeroOrMore;
  dz.doc =
      "A damping zone (numerical beach) along x: after every step the fluid velocity is "
      "multiplied by max(0, 1 - dt beta f), f = 0 before 'start', xi^2 in between (xi = (x - "
      "start)/(end - start)), 1 from 'end' on; end < start damps towards -x. Both ends inside "
      "the inner x range of a <tank> (or the <domain> without tanks). Make it 1-2 wavelengths "
      "long (docs/WAVES.md).";
  dz.attrs = {
      required(real("start", "m", Range{}, "Where damping begins (f = 0).")),
      required(real("end", "m", Range{}, "Where it reaches full strength (f = 1).")),
      with_default(real("beta", "1/s", at_least(0.0), "Damping rate at full strength."),
                   format_real(damping_defaults.beta)),
  };
  s.push_back(dz);

  const sph::VegetationZoneSceneSpec vegetation_defaults;
  ElementDef vz;
  vz.name = "vegetation_zone";
  vz.parent = "fluid";
  vz.occurs = Occurs::ZeroOrMore;
  vz.doc =
      "A canopy drag region (docs/CANOPY.md): a rigid canopy of 'density' stems per m^2 of "
      "diameter D in the box [lo, hi] (lo's z is the bed, hi's z the top of the canopy; in 2D "
      "y is not used), represented by its volume-averaged drag and added mass on the fluid "
      "particles inside: (1 + c) du/dt = a_SPH - K |u| u with K = C_D a / (2 (1 - phi)), c = "
      "C_A phi / (1 - phi), frontal area per volume a = N D, solid fraction phi = N pi D^2 / 4. "
      "Applied after every step: the step's velocity increment divided by 1 + c, then the "
      "exact solution of du/dt = -K/(1 + c) |u| u over dt (stable for any K |u| dt). No "
      "particles are created; the box must lie inside the <domain> (x, and y in 3D).";
  vz.attrs = {
      optional_name("Name, used in messages and --set keys."),
      required(vector3("lo", "m", false, "Lower corner: the start of the canopy and the bed.")),
      required(vector3("hi", "m", false, "Upper corner: the end of the canopy and its top.")),
      required(real("diameter", "m", greater_than(0.0), "Stem diameter D.")),
      required(real("density", "1/m^2", greater_than(0.0), "Stems per square metre of bed N.")),
  };
  add_morison_coefficients(vz, "Canopy: ", vegetation_defaults.drag, vegetation_defaults.cd,
                           vegetation_defaults.ca);
  s.push_back(vz);

  const sph::WaveWindowSceneSpec window_defaults;
  ElementDef ww;
  ww.name = "wave_window";
  ww.parent = "fluid";
  ww.doc =
      "A wave window (docs/WAVES.md, \"Wave window\"): a short fluid domain that carries a "
      "target wave with no paddle, ramp or beach. The window fills the inner region of the "
      "scene's one <tank> (no <fluid_box>) with fluid under the target's surface h + eta(x, 0) "
      "(bed at the tank's lo z), the target's velocity and its hydrostatic-plus-dynamic "
      "pressure, so the wave is there from t = 0. At each end of the tank's inner x range a "
      "relaxation zone of length 'zone' blends the fluid velocity towards the target's after "
      "every step: v += (1 - exp(-rate dt w)) (u_target - v), with Jacobsen et al. (2012)'s "
      "weight w = (exp(xi^3.5) - 1)/(e - 1), xi = 0 at the zone's inner edge, 1 at the end; no "
      "particle is created or removed. The target: a 2nd-order (order 2) or linear (order 1) "
      "Stokes wave, theta = k (x - x0) - omega t + phase. The ends are the tank's walls, or "
      "periodic in x (the tank spanning a periodic domain a whole number of wavelengths long). "
      "In 3D the domain must be periodic in y and the tank at least 6 h wide. Ursell-number and "
      "breaking (Miche) warnings as for the <wavemaker>. source=\"record\": the target is a "
      "coarser run's <nesting_record> instead (docs/WAVES.md, \"Nested windows\"): its "
      "surface and velocity interpolated in x, z and t, hydrostatic pressure below its "
      "surface, and pistons that follow its whole volume flux. Not done: a current plus a "
      "wave, JONSWAP seas.";
  ww.attrs = {
      with_default(word("source", words_of<sph::WindowSource>(),
                        "stokes: the Stokes wave of order, height, period and phase; jonswap: "
                        "a linear JONSWAP sea of hs, tp, gamma, seed and components "
                        "(hydro::JonswapSea, as the <wavemaker>'s, theta_i = k_i (x - x0) - "
                        "omega_i t - phi_i); record: the nesting record 'record' of a coarser "
                        "run."),
                   word_of(window_defaults.source)),
      text("record",
           "source=\"record\": path of the coarser run's <nesting_record> file (<name>.h5), "
           "relative to this case file's folder. It must cover the window's x range, its "
           "depth and the run's end_time."),
      with_default(real("record_start", "s", at_least(0.0),
                        "source=\"record\": the record's time at the window's t = 0."),
                   format_real(window_defaults.record_start)),
      real("piston_cutoff", "Hz", greater_than(0.0),
           "source=\"record\": the pistons follow the record's flux (bed to still level, its "
           "mean taken out) without its components above this frequency (a piston moving at "
           "a bound harmonic radiates a free one; the zones impose the bound ones). Absent: "
           "1.5 times the frequency of the flux's largest component."),
      with_default(integer("order", between(1, false, 2, false),
                           "Target wave theory: 1, linear; 2, second-order Stokes."),
                   "2"),
      real("height", "m", greater_than(0.0), "source=\"stokes\": wave height H."),
      real("period", "s", greater_than(0.0), "source=\"stokes\": wave period T."),
      real("depth", "m", greater_than(0.0),
           "Still-water depth h above the tank's bed. Absent: the <fluid> h_swl."),
      with_default(
          real("phase", "rad", Range{}, "Phase at x0 and t = 0 (0: a crest at x0 at t = 0)."),
          format_real(window_defaults.phase)),
      real("x0", "m", Range{},
           "Reference x of the phase (stokes, jonswap). Absent: the window's centre."),
      required(real("zone", "m", greater_than(0.0),
                    "Length of each relaxation zone, from each end inwards (less than half the "
                    "window).")),
      with_default(real("rate", "1/s", at_least(0.0),
                        "Relaxation rate at full weight (the zone's outer end)."),
                   format_real(window_defaults.rate)),
      with_default(word("relax", words_of<sph::WindowRelaxation>(),
                        "velocity: the zones relax the velocity; velocity_density: also the "
                        "density, towards the target's pressure (hydrostatic plus the linear "
                        "dynamic part)."),
                   word_of(window_defaults.relax)),
      with_default(word("ends", words_of<sph::WindowEnds>(),
                        "pistons: a piston at each end (moving boundary particles, "
                        "'piston_layers' thick, faces at rest at start and end) moves so that "
                        "the volume flux through it is the target's linear flux, X(t) = a/(kh) "
                        "(sin theta(x, 0) - sin theta(x, t)); boundary=\"dbc\" only. walls: "
                        "the tank's end walls (fixed) close the window, whose volume then "
                        "cannot follow the wave's (docs/WAVES.md: the first harmonic at the "
                        "centre is 90 % low); periodic: the domain is periodic in x and the "
                        "window a whole number of wavelengths long (within dp)."),
                   word_of(window_defaults.ends)),
      real("start", "m", Range{},
           "ends=\"pistons\": x of the start piston's face at rest, a multiple of dp, with "
           "room behind it in the tank for its layers and stroke. Absent: the tank's inner lo "
           "x (which leaves no room)."),
      real("end", "m", Range{},
           "ends=\"pistons\": x of the end piston's face at rest (as start). Absent: the "
           "tank's inner hi x."),
      with_default(integer("piston_layers", between(1, false, 20, false),
                           "ends=\"pistons\": piston thickness in particle layers."),
                   format_int(window_defaults.piston_layers)),
  };
  add_jonswap_attributes(ww, "source=\"jonswap\": ", "source", sph::WindowSource::Jonswap, true);
  ww.rules.insert(ww.rules.end(),
                  {
                      required_when("height", "source", sph::WindowSource::Stokes),
                      required_when("period", "source", sph::WindowSource::Stokes),
                      only_when("height", "source", sph::WindowSource::Stokes),
                      only_when("period", "source", sph::WindowSource::Stokes),
                      only_when("phase", "source", sph::WindowSource::Stokes),
                      required_when("record", "source", sph::WindowSource::Record),
                      only_when("record", "source", sph::WindowSource::Record),
                      only_when("record_start", "source", sph::WindowSource::Record),
                      only_when("piston_cutoff", "source", sph::WindowSource::Record),
                      only_when("start", "ends", sph::WindowEnds::Pistons),
                      only_when("end", "ends", sph::WindowEnds::Pistons),
                      only_when("piston_layers", "ends", sph::WindowEnds::Pistons),
                  });
  s.push_back(ww);
}

// The attributes of a stem but its name, and the rules among them: one definition for an
// explicit <stem> and a <canopy>'s template <stem>.
std::vector<AttrDef> stem_attributes() {
  const mb::RodSpec rod_defaults;
  return {
      required(real("length", "m", greater_than(0.0), "Stem length L.")),
      required(real("diameter", "m", greater_than(0.0), "Diameter D of the circular section.")),
      required(real("youngs_modulus", "Pa", greater_than(0.0), "Young's modulus E.")),
      real("shear_modulus", "Pa", greater_than(0.0), "Shear modulus G (or give poisson_ratio)."),
      real("poisson_ratio", "", between(-1.0, true, 0.5, false),
           "Poisson ratio nu (or give shear_modulus); G = E / (2 (1 + nu))."),
      required(real("density", "kg/m^3", greater_than(0.0), "Density of the stem material.")),
      required(integer("segments", between(1, false, 10000, false),
                       "Number N of rigid segments of the discrete chain.")),
      with_default(word("joints", words_of<mb::JointPlacement>(),
                        "Spring placement. hencky: half-element base spring (2EI/l), tip "
                        "deflection error O(1/N^2); segment_ends: every spring EI/l, O(1/N)."),
                   word_of(rod_defaults.joints)),
      required(vector3("base", "m", false, "Clamp point.")),
      required(vector3("direction", "", true,
                       "Direction from base to tip; nonzero, normalised on parse.")),
      with_default(real("damping_time", "s", at_least(0.0),
                        "Kelvin-Voigt time constant beta: joint damping c = beta * k."),
                   format_real(rod_defaults.damping_time)),
      with_default(word("section", {"circle"},
                        "Cross-section shape. circle: solid circle of "
                        "diameter D."),
                   "circle"),
  };
}

std::vector<RuleDef> stem_rules() {
  using K = RuleDef::Kind;
  return {
      rule(K::ExactlyOneOf, "shear_modulus", "poisson_ratio"),
      rule(K::Less, "diameter", "length", "a stem is slender"),
  };
}

std::vector<ElementDef> build_schema() {
  const SolverSpec solver_defaults;
  const RunSpec run_defaults;
  const LineLoadSpec line_load_defaults;
  const BuoyancySpec buoyancy_defaults;
  using K = RuleDef::Kind;

  std::vector<ElementDef> s;

  ElementDef kelp;
  kelp.name = "kelp";
  kelp.occurs = Occurs::RequiredOnce;
  kelp.doc =
      "Root element of a case file: one scene, either clamped flexible stems integrated as a "
      "multibody chain (<stem>, optionally in a prescribed flow with Morison hydrodynamics, "
      "<hydrodynamics>) or an SPH fluid scene (<fluid>).";
  kelp.attrs = {
      name_attr("Case name; used in output file names and reports."),
      text("description", "Free text describing the case."),
  };
  kelp.rules = {rule(K::AtLeastOneChildOf, "stem canopy fluid", "", "the scene")};
  s.push_back(kelp);

  ElementDef gravity;
  gravity.name = "gravity";
  gravity.parent = "kelp";
  gravity.doc =
      "Uniform gravitational acceleration acting on every stem and on the fluid. Absent: no "
      "gravity. A 2D fluid scene lies in the x-z plane: give y = 0.";
  gravity.attrs = {
      required(vector3("acceleration", "m/s^2", false, "Acceleration vector, e.g. \"0 0 -9.81\".")),
  };
  s.push_back(gravity);

  ElementDef buoyancy;
  buoyancy.name = "buoyancy";
  buoyancy.parent = "kelp";
  buoyancy.doc =
      "Buoyancy of fully submerged stems: a force -rho_fluid V g on every segment. "
      "Absent: no buoyancy.";
  buoyancy.attrs = {
      with_default(real("fluid_density", "kg/m^3", greater_than(0.0), "Density of the fluid."),
                   format_real(buoyancy_defaults.fluid_density)),
  };
  buoyancy.rules = {rule(K::RequiresElement, "", "gravity", "buoyancy is -rho_fluid V g"),
                    rule(K::RequiresElement, "", "stem canopy", "it acts on stems")};
  s.push_back(buoyancy);

  ElementDef solver;
  solver.name = "solver";
  solver.parent = "kelp";
  solver.doc =
      "Settings of the SUNDIALS IDA integrator of the stems. Absent: all defaults. (The SPH "
      "fluid's time step is set by <fluid> cfl.)";
  solver.rules = {rule(K::RequiresElement, "", "stem canopy", "it integrates stems")};
  solver.attrs = {
      with_default(real("rtol", "", between(0.0, true, 1e-2, false), "Relative tolerance."),
                   format_real(solver_defaults.rtol)),
      with_default(real("atol", "m", greater_than(0.0),
                        "Absolute tolerance on positions (scaled for the other unknowns)."),
                   format_real(solver_defaults.atol)),
      with_default(integer("max_order", between(1, false, 5, false), "Highest BDF order."),
                   format_int(solver_defaults.max_order)),
      with_default(integer("max_steps", at_least(1), "IDA steps allowed per output interval."),
                   format_int(solver_defaults.max_steps)),
  };
  s.push_back(solver);

  ElementDef run;
  run.name = "run";
  run.parent = "kelp";
  run.occurs = Occurs::RequiredOnce;
  run.doc = "What to compute and for how long.";
  run.attrs = {
      required(word("mode", words_of<RunSpec::Mode>(),
                    "dynamic: time history from the initial state; static: run the damped "
                    "dynamics until the stems come to rest and report the equilibrium "
                    "(stems only; a <fluid> scene runs dynamic).")),
      required(real("end_time", "s", greater_than(0.0),
                    "dynamic: simulated duration; static: time after which the search for "
                    "equilibrium gives up.")),
      required(real("output_interval", "s", greater_than(0.0),
                    "Time between output frames (fluid: between snapshots unless <output> "
                    "interval is given).")),
      with_default(real("tolerance", "", greater_than(0.0),
                        "static only: converged when max speed * T1 < tolerance * L "
                        "(T1: first-mode period, L: stem length)."),
                   format_real(run_defaults.static_tolerance)),
      real("checkpoint_interval", "s", greater_than(0.0),
           "Simulated time between checkpoints (DIR/checkpoint.h5, the whole state, written "
           "aside and renamed; `kelp run --resume` continues from it, docs/OUTPUT.md). A "
           "fluid writes it after the first step at or past each multiple, stems at the output "
           "frame at or past it. Absent: none (a run stopped by SIGINT or SIGTERM still writes "
           "one)."),
      real("checkpoint_wall_interval", "s", greater_than(0.0),
           "Wall-clock time between checkpoints, as checkpoint_interval (both may be given: "
           "whichever is due first). Absent: none."),
  };
  run.rules = {
      rule(K::LessOrEqual, "output_interval", "end_time"),
      only_when("tolerance", "mode", RunSpec::Mode::Static),
  };
  s.push_back(run);

  ElementDef stem;
  stem.name = "stem";
  stem.parent = "kelp";
  stem.occurs = Occurs::ZeroOrMore;
  stem.doc =
      "One flexible stem (Euler-Bernoulli rod), clamped at `base` and pointing along "
      "`direction`, discretised into rigid segments joined by bending/torsion springs.";
  stem.attrs = {name_attr("Stem name, unique among stems; used in output file names.")};
  for (AttrDef& a : stem_attributes())
    stem.attrs.push_back(std::move(a));
  stem.rules = {rule(K::UniqueAmongSiblings, "name", "")};
  for (RuleDef& r : stem_rules())
    stem.rules.push_back(std::move(r));
  s.push_back(stem);

  ElementDef line_load;
  line_load.name = "line_load";
  line_load.parent = "stem";
  line_load.doc = "Uniform distributed dead load along the whole stem (fixed world direction).";
  line_load.attrs = {
      required(real("q", "N/m", at_least(0.0), "Load per unit length.")),
      with_default(vector3("direction", "", true, "Load direction; nonzero, normalised on parse."),
                   format_vector(line_load_defaults.direction)),
  };
  s.push_back(line_load);

  ElementDef tip_load;
  tip_load.name = "tip_load";
  tip_load.parent = "stem";
  tip_load.doc = "Point dead load at the stem tip (fixed world direction).";
  tip_load.attrs = {
      required(vector3("force", "N", false, "Force vector.")),
  };
  s.push_back(tip_load);

  ElementDef initial_velocity;
  initial_velocity.name = "initial_velocity";
  initial_velocity.parent = "stem";
  initial_velocity.doc = "Velocity field of the stem at t = 0. Absent: the stem starts at rest.";
  initial_velocity.attrs = {
      required(word("shape", {"first_mode"},
                    "first_mode: v(x) = tip_speed * phi1(x) / phi1(L), phi1 the first "
                    "cantilever mode.")),
      required(real("tip_speed", "m/s", Range{}, "Speed of the tip at t = 0.")),
      required(vector3("direction", "", true,
                       "Velocity direction; nonzero, normalised on parse, perpendicular to "
                       "the stem.")),
  };
  initial_velocity.rules = {rule(K::PerpendicularToParent, "direction", "direction")};
  s.push_back(initial_velocity);

  const coupling::CouplingOptions coupling_defaults;
  ElementDef coupling;
  coupling.name = "coupling";
  coupling.parent = "stem";
  coupling.doc =
      "How the stem is coupled to a 3D <fluid> scene (docs/COUPLING.md). In a case with "
      "<fluid dimension=\"3\"> every stem is two-way coupled to the fluid: boundary particles "
      "on the stem move with its segments, the fluid's force on them drives the chain. The "
      "stem's weight comes from its own density (<gravity>); buoyancy and hydrodynamic forces "
      "come from the fluid. Absent: all defaults. Only in a case with a 3D <fluid>. "
      "model=\"morison\": a sub-resolution stem (docs/CANOPY.md) without particles: each "
      "segment feels the Morison force (drag, Froude-Krylov and added mass of the flow, "
      "buoyancy; the formula of <hydrodynamics>) of the fluid velocity and acceleration "
      "sampled at the centre of its submerged part (Shepard kernel weights over the fluid), "
      "and the opposite force goes to the same fluid particles with the same weights.";
  coupling.attrs = {
      with_default(word("model", words_of<coupling::StemCouplingModel>(),
                        "particles: boundary particles on the stem (resolved); morison: Morison "
                        "forces from the sampled fluid, no particles (a stem thinner than dp)."),
                   word_of(coupling_defaults.model)),
      real("envelope", "m", greater_than(0.0),
           "Diameter of the cylinder of particles the fluid sees (>= diameter; e.g. 2 dp for a "
           "stem thinner than 2 dp). The chain keeps the structural section's EI and mass. "
           "Absent: the stem's diameter."),
      with_default(word("lattice", words_of<coupling::StemLattice>(),
                        "Particles of a cross-section. cartesian: the fluid's lattice points "
                        "within the envelope (matches the displaced fluid when the base is on "
                        "a lattice corner, x = k dp); cylindrical: concentric rings (only for "
                        "envelope >> dp)."),
                   word_of(coupling_defaults.particles.lattice)),
      with_default(word("fill", words_of<coupling::StemFill>(),
                        "filled: a solid cylinder of particles; shell: only the outer "
                        "shell_rings rings, the tip capped."),
                   word_of(coupling_defaults.particles.fill)),
      with_default(integer("shell_rings", between(1, false, 100, false),
                           "Rings (cartesian: layers of dp) kept by fill=\"shell\"."),
                   format_int(coupling_defaults.particles.shell_rings)),
      with_default(real("added_mass", "", at_least(0.0),
                        "Artificial added mass per segment, as a multiple of rho0 A_section l "
                        "(stabilises light stems; 0: off)."),
                   format_real(coupling_defaults.added_mass_coefficient)),
      with_default(real("filter_time", "s", greater_than(0.0),
                        "Smoothing time of the acceleration the added mass acts on (dt << "
                        "filter_time << 1/omega_1 of the stem)."),
                   format_real(coupling_defaults.added_mass_filter_time)),
      with_default(word("stages", words_of<coupling::StageCoupling>(),
                        "When the chain advances in a symplectic step. corrector_only: once, "
                        "under the mid-step force (exact momentum exchange); each_stage: at the "
                        "predictor and the corrector."),
                   word_of(coupling_defaults.stages)),
      with_default(word("hydrostatic", words_of<coupling::StemHydrostatics>(),
                        "The still-water part of the fluid's pressure force on the stem. "
                        "particles: all of it from the particle sums; exact: the particles "
                        "carry only the departure from the still-water pressure rho0 g (h_swl - "
                        "z) (bed at z = 0), the still-water part is integrated exactly over "
                        "each segment's wetted faces (the buoyancy a bent stem's kinks lose at "
                        "a coarse dp; docs/COUPLING.md, \"Hydrostatic split\")."),
                   word_of(coupling_defaults.hydrostatic)),
      with_default(word("density", words_of<coupling::StemDensity>(),
                        "The stem particles' density (hence pressure). continuity: DBC, the "
                        "continuity equation over their fluid neighbours, kept >= rho0; "
                        "fluid_average: set before every evaluation from the fluid around each "
                        "particle, the Shepard average of the fluid's pressure plus the "
                        "hydrostatic and inertial difference (Adami et al. 2012; a swaying "
                        "stem's DBC densities drift, docs/COUPLING.md). Not with "
                        "boundary=\"mdbc\"."),
                   word_of(coupling_defaults.density)),
  };
  coupling.rules = {
      only_when("shell_rings", "fill", coupling::StemFill::Shell),
      only_when("drag", "model", coupling::StemCouplingModel::Morison),
      only_when("cd", "model", coupling::StemCouplingModel::Morison),
      only_when("ca", "model", coupling::StemCouplingModel::Morison),
  };
  add_morison_coefficients(coupling, "model morison: ", coupling_defaults.morison.morison.drag_law,
                           coupling_defaults.morison.morison.cd,
                           coupling_defaults.morison.morison.ca);
  s.push_back(coupling);

  const CanopySpec canopy_defaults;
  ElementDef canopy;
  canopy.name = "canopy";
  canopy.parent = "kelp";
  canopy.occurs = Occurs::ZeroOrMore;
  canopy.doc =
      "A generated canopy of resolved stems (docs/CANOPY.md, \"Generated canopies\"): copies of "
      "its template <stem> with their bases spread over the rectangle [lo, hi] of the bed (the "
      "bed's z is the template's base z), named NAME_000, NAME_001, ... (three or more digits) "
      "in the order generated (row by row from lo; random: as placed). Each generated stem is "
      "a <stem> of the case like any other (its own chain, loads, coupling and "
      "NAME_012_tip.csv); the canopy also writes NAME.csv, every stem's base and tip at every "
      "output time (docs/OUTPUT.md).";
  canopy.attrs = {
      name_attr("Canopy name, unique among canopies; the prefix of its stems' names."),
      required(vector2("lo", "m", "Lower corner (x, y) of the region where the bases stand.")),
      required(vector2("hi", "m", "Upper corner (x, y) of the region; hi > lo in x and y.")),
      real("density", "1/m^2", greater_than(0.0),
           "Stems per square metre of bed n (or give spacing): a lattice's spacing is "
           "1/sqrt(n); random: round(n * area) stems."),
      real("spacing", "m", greater_than(0.0),
           "Distance s between neighbouring stems of a lattice (or give density; random: the "
           "density 1/s^2)."),
      required(word("arrangement", words_of<CanopyArrangement>(),
                    "aligned: a square lattice of the spacing, as many columns and rows as fit "
                    "(at least one), centred in the region; staggered: the same lattice with "
                    "every other row shifted by half a spacing; random: sequential random "
                    "placement (seed), surfaces at least min_gap apart, at most " +
                        format_int(kRandomAttemptsPerStem) + " tries per stem.")),
      with_default(integer("seed", between(0, false, 2147483647, false),
                           "arrangement random: seed of the placement (std::mt19937_64)."),
                   format_int(canopy_defaults.layout.seed)),
      with_default(real("min_gap", "m", at_least(0.0),
                        "arrangement random: least distance between two stems' surfaces."),
                   format_real(canopy_defaults.layout.min_gap)),
  };
  canopy.rules = {
      rule(K::UniqueAmongSiblings, "name", ""),
      rule(K::ExactlyOneOf, "density", "spacing"),
      only_when("seed", "arrangement", CanopyArrangement::Random),
      only_when("min_gap", "arrangement", CanopyArrangement::Random),
  };
  s.push_back(canopy);

  ElementDef canopy_stem;
  canopy_stem.name = "stem";
  canopy_stem.parent = "canopy";
  canopy_stem.occurs = Occurs::RequiredOnce;
  canopy_stem.doc =
      "The template of a canopy's stems: the attributes (but name) and child elements of a "
      "<stem>, the same for every generated stem; its base's x and y are replaced by each "
      "stem's place in the region, its z is the bed.";
  canopy_stem.attrs = stem_attributes();
  canopy_stem.rules = stem_rules();
  s.push_back(canopy_stem);

  const HydrodynamicsSpec hydro_defaults;
  const WavesSpec waves_defaults;
  const CurrentSpec current_defaults;
  ElementDef hydro;
  hydro.name = "hydrodynamics";
  hydro.parent = "kelp";
  hydro.doc =
      "Reduced-order hydrodynamics: every stem in a prescribed flow (one flow child: <waves>, "
      "<current> or <velocity_record>) with Morison forces on each segment's submerged part: "
      "normal drag 1/2 rho C_D D |u_n| u_n, skin friction 1/2 rho C_F pi D |u_t| u_t, inertia "
      "rho (1 + C_A) A du_n/dt - rho C_A A x''_n, and buoyancy -rho V_submerged g (with "
      "<gravity>). Relative velocity u - x'; the part above the free surface gets no fluid "
      "force. No particles are created.";
  hydro.attrs = {
      required(word("model", {"morison"},
                    "morison: Morison-type forces from the prescribed flow kinematics.")),
      with_default(real("fluid_density", "kg/m^3", greater_than(0.0), "Density rho of the water."),
                   format_real(hydro_defaults.fluid_density)),
      with_default(word("drag", words_of<HydrodynamicsSpec::DragLaw>(),
                        "Drag coefficient. luhar_nepf: C_D = max(1.95, 10 KC^(-1/3)) with KC = "
                        "U_w T / D from the flow's oscillation at each segment (1.95 in steady "
                        "flow); constant: C_D = cd."),
                   word_of(hydro_defaults.drag)),
      with_default(real("cd", "", at_least(0.0), "Constant normal drag coefficient C_D."),
                   format_real(hydro_defaults.cd)),
      with_default(real("cf", "", at_least(0.0),
                        "Tangential skin-friction coefficient C_F (on the perimeter pi D)."),
                   format_real(hydro_defaults.cf)),
      with_default(real("ca", "", at_least(0.0),
                        "Added-mass coefficient C_A (Luhar & Nepf's C_M = 1); inertia "
                        "coefficient 1 + C_A."),
                   format_real(hydro_defaults.ca)),
  };
  hydro.rules = {
      only_when("cd", "drag", hydro::MorisonParams::DragLaw::Constant),
      rule(K::ExcludesElement, "", "buoyancy", "the hydrodynamics includes the buoyancy"),
      rule(K::ExactlyOneChildOf, "waves current velocity_record", ""),
      rule(K::RequiresElement, "", "stem canopy", "it acts on stems"),
  };
  s.push_back(hydro);

  ElementDef waves;
  waves.name = "waves";
  waves.parent = "hydrodynamics";
  waves.doc =
      "Regular waves along +x from second-order Stokes theory; bed at z = 0, still water level "
      "at z = depth (kelp's world frame, gravity along -z). The dispersion relation uses g = "
      "|<gravity> acceleration| (9.81 m/s^2 without <gravity> or with a zero vector).";
  waves.attrs = {
      with_default(word("theory", {"stokes2"}, "stokes2: second-order Stokes waves."), "stokes2"),
      required(real("height", "m", greater_than(0.0), "Wave height H (crest to trough).")),
      required(real("period", "s", greater_than(0.0), "Wave period T.")),
      required(real("depth", "m", greater_than(0.0), "Still water depth h.")),
      with_default(real("phase_at", "m", Range{},
                        "x of the point where the wave phase is 'phase' at t = 0 (e.g. the "
                        "stem base)."),
                   format_real(waves_defaults.phase_at)),
      with_default(real("phase", "rad", Range{},
                        "Wave phase k (x - phase_at) - omega t + phase at x = phase_at, t = 0; 0: "
                        "a crest."),
                   format_real(waves_defaults.phase)),
  };
  waves.rules = {rule(K::Less, "height", "depth", "the wave must not dry the bed")};
  s.push_back(waves);

  ElementDef current;
  current.name = "current";
  current.parent = "hydrodynamics";
  current.doc =
      "Horizontal current U(t) f(z) with U(t) = speed + amplitude sin(2 pi t / period + phase) "
      "(steady when period = 0) and the depth profile f(z) = 1 (uniform) or (z / depth)^exponent "
      "(power); flat free surface at z = depth.";
  current.attrs = {
      required(real("depth", "m", greater_than(0.0), "Water depth h (free surface at z = h).")),
      required(real("speed", "m/s", Range{}, "Steady speed U0.")),
      with_default(real("amplitude", "m/s", Range{}, "Oscillation amplitude U1."),
                   format_real(current_defaults.amplitude)),
      with_default(real("period", "s", at_least(0.0), "Oscillation period; 0: steady."),
                   format_real(current_defaults.period)),
      with_default(real("phase", "rad", Range{}, "Oscillation phase."),
                   format_real(current_defaults.phase)),
      with_default(vector3("direction", "", true,
                           "Flow direction, horizontal; nonzero, normalised on parse."),
                   format_vector(current_defaults.direction)),
      with_default(word("profile", words_of<CurrentSpec::Profile>(),
                        "uniform: f = 1; power: f(z) = (z / depth)^exponent."),
                   word_of(current_defaults.profile)),
      with_default(real("exponent", "", greater_than(0.0), "Power-law profile exponent."),
                   format_real(current_defaults.exponent)),
  };
  current.rules = {only_when("exponent", "profile", hydro::CurrentParams::Profile::Power)};
  s.push_back(current);

  ElementDef record;
  record.name = "velocity_record";
  record.parent = "hydrodynamics";
  record.doc =
      "A measured velocity record: CSV with a header 'time,u@Z1,u@Z2,...,w@Z1,...' (Z: height "
      "above the bed [m]) and one row per time; linear interpolation in time and height, held "
      "constant outside the heights. The record must cover the run.";
  record.attrs = {
      required(text("file", "CSV file, relative to the case file's directory.")),
      required(real("depth", "m", greater_than(0.0), "Water depth h (free surface at z = h).")),
      with_default(vector3("direction", "", true,
                           "Direction of the horizontal velocity u; nonzero, normalised."),
                   "1 0 0"),
  };
  s.push_back(record);

  add_fluid_elements(s);
  return s;
}

std::string lower(const std::string& s) {
  std::string r = s;
  for (char& c : r)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

std::string bound_text(double v, AttrType type) {
  if (type == AttrType::Integer)
    return format_int(static_cast<long>(v));
  return format_real(v);
}

}  // namespace

const AttrDef* ElementDef::find_attr(const std::string& attr_name) const {
  for (const AttrDef& a : attrs) {
    if (a.name == attr_name)
      return &a;
  }
  return nullptr;
}

const std::vector<ElementDef>& schema() {
  static const std::vector<ElementDef> table = build_schema();
  return table;
}

const ElementDef& root_element() {
  return schema().front();
}

const ElementDef* find_child(const ElementDef& parent, const std::string& name) {
  for (const ElementDef& e : schema()) {
    if (e.parent == parent.name && e.name == name)
      return &e;
  }
  return nullptr;
}

std::vector<const ElementDef*> children_of(const ElementDef& parent) {
  std::vector<const ElementDef*> out;
  for (const ElementDef& e : schema()) {
    if (e.parent == parent.name)
      out.push_back(&e);
  }
  return out;
}

const ElementDef* find_element_anywhere(const std::string& name) {
  for (const ElementDef& e : schema()) {
    if (e.name == name)
      return &e;
  }
  return nullptr;
}

std::string type_and_range_text(const AttrDef& attr) {
  switch (attr.type) {
    case AttrType::Real:
    case AttrType::Integer: {
      const std::string kind = attr.type == AttrType::Real ? "real" : "integer";
      const Range& r = attr.range;
      if (r.has_min && r.has_max) {
        return kind + " in " + (r.min_open ? "(" : "[") + bound_text(r.min, attr.type) + ", " +
               bound_text(r.max, attr.type) + (r.max_open ? ")" : "]");
      }
      if (r.has_min)
        return kind + (r.min_open ? " > " : " >= ") + bound_text(r.min, attr.type);
      if (r.has_max)
        return kind + (r.max_open ? " < " : " <= ") + bound_text(r.max, attr.type);
      return kind;
    }
    case AttrType::Vector2:
      return "vector \"x y\"";
    case AttrType::Vector3:
      if (attr.normalise)
        return "nonzero vector \"x y z\" (normalised)";
      if (attr.nonzero)
        return "nonzero vector \"x y z\"";
      return "vector \"x y z\"";
    case AttrType::Word: {
      std::string out = "one of: ";
      for (std::size_t i = 0; i < attr.words.size(); ++i) {
        out += (i ? ", " : "") + attr.words[i];
      }
      return out;
    }
    case AttrType::Name:
      return "name of letters, digits, '_' and '-'";
    case AttrType::Text:
      return "any text";
  }
  return "";
}

std::string allowed_text(const AttrDef& attr) {
  std::string out = type_and_range_text(attr);
  if (!attr.unit.empty())
    out += " [" + attr.unit + "]";
  return out;
}

std::string rule_text(const ElementDef& owner, const RuleDef& rule) {
  std::string out;
  switch (rule.kind) {
    case RuleDef::Kind::ExactlyOneOf:
      out = "exactly one of '" + rule.a + "' or '" + rule.b + "'";
      break;
    case RuleDef::Kind::OnlyWhenWord:
      out = "'" + rule.a + "' only with " + rule.b + "=\"" + rule.word + "\"";
      break;
    case RuleDef::Kind::RequiredWhenWord:
      out = "'" + rule.a + "' required with " + rule.b + "=\"" + rule.word + "\"";
      break;
    case RuleDef::Kind::Less:
      out = rule.a + " < " + rule.b;
      break;
    case RuleDef::Kind::LessOrEqual:
      out = rule.a + " <= " + rule.b;
      break;
    case RuleDef::Kind::RequiresElement: {
      std::istringstream names(rule.b);
      std::string n, list;
      while (names >> n)
        list += (list.empty() ? "<" : " or <") + n + ">";
      out = "needs a " + list + " element in <" + owner.parent + ">";
      break;
    }
    case RuleDef::Kind::PerpendicularToParent:
      out = "'" + rule.a + "' perpendicular to the '" + rule.b + "' of the enclosing <" +
            owner.parent + ">";
      break;
    case RuleDef::Kind::UniqueAmongSiblings:
      out = "'" + rule.a + "' unique among <" + owner.name + "> elements";
      break;
    case RuleDef::Kind::ExcludesElement:
      out = "no <" + rule.b + "> element in <" + owner.parent + ">";
      break;
    case RuleDef::Kind::ExactlyOneChildOf:
    case RuleDef::Kind::AtLeastOneChildOf: {
      std::istringstream names(rule.a);
      std::string n, list;
      while (names >> n)
        list += (list.empty() ? "<" : ", <") + n + ">";
      out =
          (rule.kind == RuleDef::Kind::ExactlyOneChildOf ? "exactly one of " : "at least one of ") +
          list + " inside <" + owner.name + ">";
      break;
    }
    case RuleDef::Kind::AtMostOneOf:
      out = "at most one of '" + rule.a + "' or '" + rule.b + "'";
      break;
  }
  if (!rule.why.empty())
    out += " (" + rule.why + ")";
  return out;
}

std::string occurs_text(Occurs occurs) {
  switch (occurs) {
    case Occurs::OptionalOnce:
      return "optional, at most once";
    case Occurs::RequiredOnce:
      return "required, exactly once";
    case Occurs::OneOrMore:
      return "required, one or more";
    case Occurs::ZeroOrMore:
      return "optional, any number";
  }
  return "";
}

int edit_distance(const std::string& a_in, const std::string& b_in) {
  // Optimal string alignment (Levenshtein plus adjacent transpositions), case-insensitive.
  const std::string a = lower(a_in);
  const std::string b = lower(b_in);
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i)
    d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j)
    d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::string closest_name(const std::string& wrong, const std::vector<std::string>& candidates) {
  std::string best;
  if (wrong.size() > kMaxSuggestLength)
    return best;
  int best_d = 1 << 30;
  for (const std::string& c : candidates) {
    const int n = static_cast<int>(c.size());
    const int threshold = n <= 3 ? 1 : (n <= 6 ? 2 : 3);
    // The distance is at least the difference of the lengths.
    if (std::abs(static_cast<int>(wrong.size()) - n) > threshold || c.size() > kMaxSuggestLength)
      continue;
    const int d = edit_distance(wrong, c);
    if (d <= threshold && d < n && d < best_d) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

std::string clip(const std::string& text) {
  if (text.size() <= kMaxQuotedChars)
    return text;
  return text.substr(0, kMaxQuotedChars) + "... (" + std::to_string(text.size()) + " bytes)";
}

std::string format_real(double value) {
  if (value == 0.0)
    return "0";
  char buf[64];
  if (value == std::floor(value) && std::abs(value) < 1e7) {
    std::snprintf(buf, sizeof buf, "%.0f", value);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value)
      break;
  }
  // Drop exponent padding: "1e-08" -> "1e-8", "1e+06" -> "1e6".
  std::string s = buf;
  const std::size_t e = s.find('e');
  if (e != std::string::npos) {
    std::string mantissa = s.substr(0, e);
    std::string exponent = s.substr(e + 1);
    std::string sign;
    if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
      if (exponent[0] == '-')
        sign = "-";
      exponent.erase(0, 1);
    }
    while (exponent.size() > 1 && exponent[0] == '0')
      exponent.erase(0, 1);
    s = mantissa + "e" + sign + exponent;
  }
  return s;
}

}  // namespace kelp::casefile
