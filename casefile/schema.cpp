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

#include "casefile/case_spec.hpp"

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

std::vector<ElementDef> build_schema() {
  const SolverSpec solver_defaults;
  const RunSpec run_defaults;
  const mb::RodSpec rod_defaults;
  const LineLoadSpec line_load_defaults;
  const BuoyancySpec buoyancy_defaults;
  using K = RuleDef::Kind;

  std::vector<ElementDef> s;

  ElementDef kelp;
  kelp.name = "kelp";
  kelp.occurs = Occurs::RequiredOnce;
  kelp.doc =
      "Root element of a case file: one scene of clamped flexible stems, integrated as a "
      "multibody chain, optionally in a prescribed flow with Morison hydrodynamics "
      "(<hydrodynamics>); SPH fluid elements are not part of the format yet.";
  kelp.attrs = {
      name_attr("Case name; used in output file names and reports."),
      text("description", "Free text describing the case."),
  };
  s.push_back(kelp);

  ElementDef gravity;
  gravity.name = "gravity";
  gravity.parent = "kelp";
  gravity.doc = "Uniform gravitational acceleration acting on every stem. Absent: no gravity.";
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
  buoyancy.rules = {rule(K::RequiresElement, "", "gravity", "buoyancy is -rho_fluid V g")};
  s.push_back(buoyancy);

  ElementDef solver;
  solver.name = "solver";
  solver.parent = "kelp";
  solver.doc = "Settings of the SUNDIALS IDA integrator. Absent: all defaults.";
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
      required(word("mode", {"dynamic", "static"},
                    "dynamic: time history from the initial state; static: run the damped "
                    "dynamics until the stems come to rest and report the equilibrium.")),
      required(real("end_time", "s", greater_than(0.0),
                    "dynamic: simulated duration; static: time after which the search for "
                    "equilibrium gives up.")),
      required(real("output_interval", "s", greater_than(0.0), "Time between output frames.")),
      with_default(real("tolerance", "", greater_than(0.0),
                        "static only: converged when max speed * T1 < tolerance * L "
                        "(T1: first-mode period, L: stem length)."),
                   format_real(run_defaults.static_tolerance)),
  };
  run.rules = {
      rule(K::LessOrEqual, "output_interval", "end_time"),
      RuleDef{K::OnlyWhenWord, "tolerance", "mode", "static", ""},
  };
  s.push_back(run);

  ElementDef stem;
  stem.name = "stem";
  stem.parent = "kelp";
  stem.occurs = Occurs::OneOrMore;
  stem.doc =
      "One flexible stem (Euler-Bernoulli rod), clamped at `base` and pointing along "
      "`direction`, discretised into rigid segments joined by bending/torsion springs.";
  stem.attrs = {
      name_attr("Stem name, unique among stems; used in output file names."),
      required(real("length", "m", greater_than(0.0), "Stem length L.")),
      required(real("diameter", "m", greater_than(0.0), "Diameter D of the circular section.")),
      required(real("youngs_modulus", "Pa", greater_than(0.0), "Young's modulus E.")),
      real("shear_modulus", "Pa", greater_than(0.0), "Shear modulus G (or give poisson_ratio)."),
      real("poisson_ratio", "", between(-1.0, true, 0.5, false),
           "Poisson ratio nu (or give shear_modulus); G = E / (2 (1 + nu))."),
      required(real("density", "kg/m^3", greater_than(0.0), "Density of the stem material.")),
      required(integer("segments", between(1, false, 10000, false),
                       "Number N of rigid segments of the discrete chain.")),
      with_default(word("joints", {"hencky", "segment_ends"},
                        "Spring placement. hencky: half-element base spring (2EI/l), tip "
                        "deflection error O(1/N^2); segment_ends: every spring EI/l, O(1/N)."),
                   rod_defaults.joints == mb::JointPlacement::Hencky ? "hencky" : "segment_ends"),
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
  stem.rules = {
      rule(K::UniqueAmongSiblings, "name", ""),
      rule(K::ExactlyOneOf, "shear_modulus", "poisson_ratio"),
      rule(K::Less, "diameter", "length", "a stem is slender"),
  };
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
      with_default(
          word("drag", {"luhar_nepf", "constant"},
               "Drag coefficient. luhar_nepf: C_D = max(1.95, 10 KC^(-1/3)) with KC = "
               "U_w T / D from the flow's oscillation at each segment (1.95 in steady "
               "flow); constant: C_D = cd."),
          hydro_defaults.drag == HydrodynamicsSpec::DragLaw::LuharNepf ? "luhar_nepf" : "constant"),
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
      RuleDef{K::OnlyWhenWord, "cd", "drag", "constant", ""},
      rule(K::ExcludesElement, "", "buoyancy", "the hydrodynamics includes the buoyancy"),
      rule(K::ExactlyOneChildOf, "waves current velocity_record", ""),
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
      with_default(word("profile", {"uniform", "power"},
                        "uniform: f = 1; power: f(z) = (z / depth)^exponent."),
                   "uniform"),
      with_default(real("exponent", "", greater_than(0.0), "Power-law profile exponent."),
                   format_real(current_defaults.exponent)),
  };
  current.rules = {RuleDef{K::OnlyWhenWord, "exponent", "profile", "power", ""}};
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
    case RuleDef::Kind::Less:
      out = rule.a + " < " + rule.b;
      break;
    case RuleDef::Kind::LessOrEqual:
      out = rule.a + " <= " + rule.b;
      break;
    case RuleDef::Kind::RequiresElement:
      out = "needs a <" + rule.b + "> element in <" + owner.parent + ">";
      break;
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
    case RuleDef::Kind::ExactlyOneChildOf: {
      std::istringstream names(rule.a);
      std::string n, list;
      while (names >> n)
        list += (list.empty() ? "<" : ", <") + n + ">";
      out = "exactly one of " + list + " inside <" + owner.name + ">";
      break;
    }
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
  int best_d = 1 << 30;
  for (const std::string& c : candidates) {
    const int n = static_cast<int>(c.size());
    const int threshold = n <= 3 ? 1 : (n <= 6 ? 2 : 3);
    const int d = edit_distance(wrong, c);
    if (d <= threshold && d < n && d < best_d) {
      best = c;
      best_d = d;
    }
  }
  return best;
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
