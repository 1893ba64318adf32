// Case-file parser: tinyxml2 DOM -> --set overrides -> schema validation -> CaseSpec.
// Validation is driven by the schema table; the builder at the end only maps validated,
// typed values onto the CaseSpec fields.
#include "casefile/parser.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>
#include <variant>

#include <tinyxml2.h>

#include "casefile/schema.hpp"
#include "hydro/input_file.hpp"

namespace kelp::casefile {

namespace {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

using Value = std::variant<double, long, Eigen::Vector3d, Eigen::Vector2d, std::string>;

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const std::size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos)
    return "";
  const std::size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::string join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += (i ? sep : "") + items[i];
  return out;
}

std::string angle(const std::string& name) {
  return "<" + name + ">";
}

std::vector<std::string> attr_names(const ElementDef& def) {
  std::vector<std::string> out;
  for (const AttrDef& a : def.attrs)
    out.push_back(a.name);
  return out;
}

std::vector<std::string> child_names(const ElementDef& def) {
  std::vector<std::string> out;
  for (const ElementDef* c : children_of(def))
    out.push_back(c->name);
  return out;
}

std::vector<std::string> all_element_names() {
  std::vector<std::string> out;
  for (const ElementDef& e : schema())
    out.push_back(e.name);
  return out;
}

bool is_valid_name(const std::string& s) {
  if (s.empty())
    return false;
  for (char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    if (!ok)
      return false;
  }
  return true;
}

// --- value parsing -------------------------------------------------------------------------

// Parses one real with full consumption. Returns "" on success, else the problem.
std::string parse_real_token(const std::string& token, double& out) {
  if (token.empty())
    return "is empty";
  if (token.find_first_of("xX") != std::string::npos)
    return "is not a number";
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0')
    return "is not a number";
  if (!std::isfinite(v))
    return "is not a finite number";
  if (v != 0.0 && std::abs(v) < std::numeric_limits<double>::min())
    return "is a denormal number (0 < |value| < " +
           format_real(std::numeric_limits<double>::min()) + ", below the smallest normal double)";
  out = v;
  return "";
}

bool in_range(const Range& r, double v) {
  if (r.has_min && (r.min_open ? !(v > r.min) : !(v >= r.min)))
    return false;
  if (r.has_max && (r.max_open ? !(v < r.max) : !(v <= r.max)))
    return false;
  return true;
}

// Parses `raw` as attribute `def`. Returns "" on success, else the problem
// ("is not a number", "is out of range", ...), to be completed with "; allowed: ...".
std::string parse_value(const AttrDef& def, const std::string& raw, Value& out) {
  const std::string s = trim(raw);
  switch (def.type) {
    case AttrType::Real: {
      double v = 0.0;
      const std::string problem = parse_real_token(s, v);
      if (!problem.empty())
        return problem;
      if (!in_range(def.range, v))
        return "is out of range";
      out = v;
      return "";
    }
    case AttrType::Integer: {
      if (s.empty())
        return "is empty";
      errno = 0;
      char* end = nullptr;
      const long v = std::strtol(s.c_str(), &end, 10);
      if (end == s.c_str() || *end != '\0') {
        double dummy = 0.0;
        return parse_real_token(s, dummy).empty() ? "is not an integer" : "is not a number";
      }
      if (errno == ERANGE || !in_range(def.range, static_cast<double>(v))) {
        return "is out of range";
      }
      out = v;
      return "";
    }
    case AttrType::Vector2:
    case AttrType::Vector3: {
      const std::size_t needed = def.type == AttrType::Vector2 ? 2 : 3;
      std::istringstream in(s);
      std::vector<std::string> tokens;  // the first `needed`; the others only counted
      std::size_t count = 0;
      for (std::string t; in >> t; ++count) {
        if (tokens.size() < needed)
          tokens.push_back(t);
      }
      if (count != needed) {
        return "has " + std::to_string(count) + " component" + (count == 1 ? "" : "s") + " (" +
               std::to_string(needed) + " needed)";
      }
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < needed; ++i) {
        double c = 0.0;
        const std::string problem = parse_real_token(tokens[i], c);
        if (!problem.empty()) {
          return "has component " + std::to_string(i + 1) + " '" + clip(tokens[i]) + "' that " +
                 problem;
        }
        v[static_cast<Eigen::Index>(i)] = c;
      }
      if (def.type == AttrType::Vector2) {
        out = Eigen::Vector2d(v.x(), v.y());
        return "";
      }
      if (def.nonzero && v.norm() == 0.0)
        return "is the zero vector";
      if (def.normalise)
        v.normalize();
      out = v;
      return "";
    }
    case AttrType::Word: {
      for (const std::string& w : def.words) {
        if (w == s) {
          out = s;
          return "";
        }
      }
      const std::string guess = closest_name(s, def.words);
      return "is not a known option" +
             (guess.empty() ? std::string() : " (did you mean '" + guess + "'?)");
    }
    case AttrType::Name:
      if (!is_valid_name(s))
        return "is not a valid name";
      out = s;
      return "";
    case AttrType::Text:
      out = raw;
      return "";
  }
  return "has an unknown type";
}

// --- overrides bookkeeping -----------------------------------------------------------------

struct Provenance {
  std::map<std::pair<const XMLElement*, std::string>, std::string> attr_set;  // -> KEY=VALUE
  std::map<const XMLElement*, std::string> created;  // element created by this KEY=VALUE
};

int element_line(const XMLElement* e) {
  for (const XMLNode* n = e; n != nullptr; n = n->Parent()) {
    if (n->GetLineNum() > 0)
      return n->GetLineNum();
  }
  return 0;
}

std::string element_tag(const XMLElement* e) {
  std::string tag = "<" + clip(e->Name());
  const char* name = e->Attribute("name");
  const ElementDef* def = find_element_anywhere(e->Name());
  if (name != nullptr && def != nullptr && def->find_attr("name") != nullptr) {
    tag += " name=\"" + clip(name) + "\"";
  }
  return tag + ">";
}

// "<stem name="s1">", "<line_load> in <stem name="s1">".
std::string element_label(const XMLElement* e, const Provenance& prov) {
  std::string label = element_tag(e);
  const XMLElement* parent = e->Parent() ? e->Parent()->ToElement() : nullptr;
  if (parent != nullptr && parent->Parent() != nullptr && parent->Parent()->ToElement()) {
    label += " in " + element_tag(parent);
  }
  const auto it = prov.created.find(e);
  if (it != prov.created.end())
    label += " (created by --set " + it->second + ")";
  return label;
}

// --- validation ----------------------------------------------------------------------------

struct Node {
  const ElementDef* def = nullptr;
  const XMLElement* xml = nullptr;
  const Node* parent = nullptr;
  int line = 0;
  std::map<std::string, Value> values;     // given or defaulted
  std::map<std::string, std::string> raw;  // given text
  std::vector<std::unique_ptr<Node>> children;

  bool given(const std::string& a) const { return raw.count(a) != 0; }
};

// A parsed value as an exact text key (equal values, equal keys).
std::string value_key(const Value& v) {
  struct Key {
    std::string operator()(double x) const { return format_exact(x); }
    std::string operator()(long x) const { return std::to_string(x); }
    std::string operator()(const Eigen::Vector3d& x) const {
      return format_exact(x.x()) + " " + format_exact(x.y()) + " " + format_exact(x.z());
    }
    std::string operator()(const Eigen::Vector2d& x) const {
      return format_exact(x.x()) + " " + format_exact(x.y());
    }
    std::string operator()(const std::string& x) const { return x; }
    static std::string format_exact(double x) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%a", x);
      return buf;
    }
  };
  return std::visit(Key{}, v);
}

class Validator {
 public:
  Validator(std::string file, const Provenance& prov) : file_(std::move(file)), prov_(prov) {}

  [[noreturn]] void fail(int line, const std::string& label, const std::string& msg) const {
    std::string prefix = file_;
    if (line > 0)
      prefix += ":" + std::to_string(line);
    throw CaseError(prefix + ": " + (label.empty() ? "" : label + ": ") + msg);
  }

  // "attribute 'segments' = '0' (from --set stem.segments=0)"
  std::string attr_quote(const Node& n, const std::string& attr) const {
    std::string q = "attribute '" + attr + "' = '" + clip(n.raw.at(attr)) + "'";
    const auto it = prov_.attr_set.find({n.xml, attr});
    if (it != prov_.attr_set.end())
      q += " (from --set " + it->second + ")";
    return q;
  }

  std::unique_ptr<Node> validate(const ElementDef& def, const XMLElement* xml, const Node* parent) {
    auto node = std::make_unique<Node>();
    node->def = &def;
    node->xml = xml;
    node->parent = parent;
    node->line = element_line(xml);
    const std::string label = element_label(xml, prov_);

    // Unknown attributes.
    for (const XMLAttribute* a = xml->FirstAttribute(); a != nullptr; a = a->Next()) {
      if (def.find_attr(a->Name()) != nullptr)
        continue;
      const std::string guess = closest_name(a->Name(), attr_names(def));
      std::string msg = "unknown attribute '" + clip(a->Name()) + "'";
      if (!guess.empty())
        msg += "; did you mean '" + guess + "'?";
      msg += " (allowed: " + join(attr_names(def)) + ")";
      const auto it = prov_.attr_set.find({xml, a->Name()});
      if (it != prov_.attr_set.end())
        msg += " (from --set " + it->second + ")";
      fail(a->GetLineNum() > 0 ? a->GetLineNum() : node->line, label, msg);
    }

    // Attributes that are part of an "exactly one of" rule are not individually required.
    std::set<std::string> in_choice;
    for (const RuleDef& r : def.rules) {
      if (r.kind == RuleDef::Kind::ExactlyOneOf) {
        in_choice.insert(r.a);
        in_choice.insert(r.b);
      }
    }

    // Known attributes: parse given ones, fill defaults, report missing ones.
    for (const AttrDef& a : def.attrs) {
      const char* text = xml->Attribute(a.name.c_str());
      if (text != nullptr) {
        node->raw[a.name] = text;
        Value v;
        const std::string problem = parse_value(a, text, v);
        if (!problem.empty()) {
          // The attribute's own line; an overridden one reports its element's line.
          const XMLAttribute* xa = xml->FindAttribute(a.name.c_str());
          const bool overridden = prov_.attr_set.count({xml, a.name}) != 0;
          fail(!overridden && xa->GetLineNum() > 0 ? xa->GetLineNum() : node->line, label,
               attr_quote(*node, a.name) + " " + problem + "; allowed: " + allowed_text(a));
        }
        node->values[a.name] = v;
      } else if (!a.default_text.empty()) {
        Value v;
        const std::string problem = parse_value(a, a.default_text, v);
        if (!problem.empty()) {
          throw std::logic_error("casefile schema: default of " + def.name + "." + a.name + " " +
                                 problem);
        }
        node->values[a.name] = v;
      } else if (a.required && in_choice.count(a.name) == 0) {
        std::string msg = "missing required attribute '" + a.name + "'";
        if (!a.unit.empty())
          msg += " [" + a.unit + "]";
        fail(node->line, label, msg + "; allowed: " + allowed_text(a));
      }
    }

    check_rules(*node, label);

    // Child elements, in document order.
    std::map<std::string, int> first_line;
    for (const XMLNode* c = xml->FirstChild(); c != nullptr; c = c->NextSibling()) {
      if (const tinyxml2::XMLText* t = c->ToText()) {
        const std::string content = trim(t->Value() ? t->Value() : "");
        if (!content.empty()) {
          const std::string shown = content.size() > 40 ? content.substr(0, 40) + "..." : content;
          fail(c->GetLineNum() > 0 ? c->GetLineNum() : node->line, label,
               "unexpected text '" + shown + "'; allowed: attributes and child elements only");
        }
        continue;
      }
      const XMLElement* ce = c->ToElement();
      if (ce == nullptr)
        continue;  // comments, processing instructions
      const std::string cname = ce->Name();
      const ElementDef* cdef = find_child(def, cname);
      if (cdef == nullptr)
        unknown_element(def, ce, label);
      const int cline = element_line(ce);
      const auto seen = first_line.find(cname);
      if (seen != first_line.end() && !repeatable(cdef->occurs)) {
        fail(cline, element_label(ce, prov_),
             "duplicate element " + angle(cname) + "; it may appear at most once in " +
                 angle(def.name) + " (first at line " + std::to_string(seen->second) + ")");
      }
      if (seen == first_line.end())
        first_line[cname] = cline;
      node->children.push_back(validate(*cdef, ce, node.get()));
    }

    // Missing required children.
    for (const ElementDef* cdef : children_of(def)) {
      if (cdef->occurs == Occurs::OptionalOnce || cdef->occurs == Occurs::ZeroOrMore ||
          first_line.count(cdef->name))
        continue;
      fail(
          node->line, label,
          "missing required element " + angle(cdef->name) + " (" + occurs_text(cdef->occurs) + ")");
    }
    check_child_rules(*node, label, first_line);
    return node;
  }

 private:
  [[noreturn]] void unknown_element(const ElementDef& def, const XMLElement* ce,
                                    const std::string& parent_label) const {
    const std::string cname = ce->Name();
    const std::vector<std::string> allowed = child_names(def);
    std::string msg = "unknown element " + angle(clip(cname));
    const std::string guess = closest_name(cname, allowed);
    const ElementDef* elsewhere = find_element_anywhere(cname);
    if (elsewhere != nullptr && elsewhere->parent != def.name) {
      msg = "element " + angle(cname) + " is not allowed in " + angle(def.name) +
            (elsewhere->parent.empty() ? "; it is the root element"
                                       : "; it belongs in " + angle(elsewhere->parent));
    } else if (!guess.empty()) {
      msg += "; did you mean " + angle(guess) + "?";
    } else {
      const std::string far = closest_name(cname, all_element_names());
      if (!far.empty() && find_element_anywhere(far)->parent != def.name) {
        msg += "; did you mean " + angle(far) + " (which belongs in " +
               angle(find_element_anywhere(far)->parent) + ")?";
      }
    }
    msg += " (allowed in " + angle(def.name) + ": " +
           (allowed.empty() ? std::string("no child elements") : join(allowed)) + ")";
    if (def.parent.empty() && (cname == "sph" || cname == "SPH" || cname == "particles")) {
      msg += "; note: an SPH fluid scene is described by <fluid> (docs/FORMAT.md)";
    }
    fail(element_line(ce), parent_label, msg);
  }

  void check_child_rules(const Node& n, const std::string& label,
                         const std::map<std::string, int>& first_line) const {
    for (const RuleDef& r : n.def->rules) {
      if (r.kind == RuleDef::Kind::AtLeastOneChildOf) {
        std::istringstream names(r.a);
        std::string name;
        bool any = false;
        while (names >> name)
          any = any || first_line.count(name) != 0;
        if (!any)
          fail(n.line, label, "missing required element; allowed: " + rule_text(*n.def, r));
        continue;
      }
      if (r.kind != RuleDef::Kind::ExactlyOneChildOf)
        continue;
      std::istringstream names(r.a);
      std::string name;
      std::vector<std::string> given;
      std::vector<int> lines;
      while (names >> name) {
        const auto it = first_line.find(name);
        if (it != first_line.end()) {
          given.push_back(angle(name) + " (line " + std::to_string(it->second) + ")");
          lines.push_back(it->second);
        }
      }
      if (given.size() == 1)
        continue;
      if (given.empty()) {
        fail(n.line, label, "missing flow element; allowed: " + rule_text(*n.def, r));
      }
      fail(*std::max_element(lines.begin(), lines.end()), label,
           "elements " + join(given) + " are all given; allowed: " + rule_text(*n.def, r));
    }
  }

  static double real_of(const Node& n, const std::string& a) {
    return std::get<double>(n.values.at(a));
  }

  void check_rules(const Node& n, const std::string& label) const {
    for (const RuleDef& r : n.def->rules) {
      switch (r.kind) {
        case RuleDef::Kind::ExactlyOneOf: {
          const AttrDef* da = n.def->find_attr(r.a);
          const AttrDef* db = n.def->find_attr(r.b);
          if (n.given(r.a) && n.given(r.b)) {
            fail(n.line, label,
                 "attributes '" + r.a + "' = '" + clip(n.raw.at(r.a)) + "' and '" + r.b + "' = '" +
                     clip(n.raw.at(r.b)) + "' are both given; allowed: " + rule_text(*n.def, r));
          }
          if (!n.given(r.a) && !n.given(r.b)) {
            fail(n.line, label,
                 "missing attribute: give exactly one of '" + r.a + "' (" + allowed_text(*da) +
                     ") or '" + r.b + "' (" + allowed_text(*db) + ")");
          }
          break;
        }
        case RuleDef::Kind::OnlyWhenWord:
          if (n.given(r.a) && n.values.count(r.b) &&
              std::get<std::string>(n.values.at(r.b)) != r.word) {
            fail(n.line, label,
                 attr_quote(n, r.a) + " is not allowed with " + r.b + "=\"" +
                     std::get<std::string>(n.values.at(r.b)) +
                     "\"; allowed: " + rule_text(*n.def, r));
          }
          break;
        case RuleDef::Kind::RequiredWhenWord:
          if (!n.given(r.a) && n.values.count(r.b) &&
              std::get<std::string>(n.values.at(r.b)) == r.word) {
            const AttrDef* da = n.def->find_attr(r.a);
            fail(n.line, label,
                 "missing attribute '" + r.a + "' (" + allowed_text(*da) + ") with " + r.b + "=\"" +
                     r.word + "\"; allowed: " + rule_text(*n.def, r));
          }
          break;
        case RuleDef::Kind::Less:
        case RuleDef::Kind::LessOrEqual: {
          if (!n.values.count(r.a) || !n.values.count(r.b))
            break;
          const double va = real_of(n, r.a);
          const double vb = real_of(n, r.b);
          const bool strict = r.kind == RuleDef::Kind::Less;
          if (strict ? !(va < vb) : !(va <= vb)) {
            fail(n.line, label,
                 attr_quote(n, r.a) + " is not " + (strict ? "less than" : "at most") + " '" + r.b +
                     "' = '" + format_real(vb) + "'; allowed: " + rule_text(*n.def, r));
          }
          break;
        }
        case RuleDef::Kind::RequiresElement: {
          const XMLElement* parent = n.xml->Parent() ? n.xml->Parent()->ToElement() : nullptr;
          if (parent == nullptr)
            break;
          std::istringstream names(r.b);
          std::vector<std::string> wanted;
          bool present = false;
          for (std::string name; names >> name;) {
            wanted.push_back(angle(name));
            present = present || parent->FirstChildElement(name.c_str()) != nullptr;
          }
          if (!present) {
            fail(n.line, label,
                 "requires a " + join(wanted, " or ") + " element in " + angle(parent->Name()) +
                     ", which is missing" + (r.why.empty() ? "" : " (" + r.why + ")"));
          }
          break;
        }
        case RuleDef::Kind::ExcludesElement: {
          const XMLElement* parent = n.xml->Parent() ? n.xml->Parent()->ToElement() : nullptr;
          const XMLElement* other =
              parent != nullptr ? parent->FirstChildElement(r.b.c_str()) : nullptr;
          if (other != nullptr) {
            fail(element_line(other), label,
                 "element " + angle(r.b) + " at line " + std::to_string(element_line(other)) +
                     " may not be given together with " + angle(n.def->name) +
                     "; allowed: " + rule_text(*n.def, r));
          }
          break;
        }
        case RuleDef::Kind::ExactlyOneChildOf:
        case RuleDef::Kind::AtLeastOneChildOf:
          break;  // checked once the children are parsed (check_child_rules)
        case RuleDef::Kind::AtMostOneOf:
          if (n.given(r.a) && n.given(r.b)) {
            fail(n.line, label,
                 "attributes '" + r.a + "' = '" + clip(n.raw.at(r.a)) + "' and '" + r.b + "' = '" +
                     clip(n.raw.at(r.b)) + "' are both given; allowed: " + rule_text(*n.def, r));
          }
          break;
        case RuleDef::Kind::PerpendicularToParent: {
          if (n.parent == nullptr || !n.values.count(r.a) || !n.parent->values.count(r.b))
            break;
          const Eigen::Vector3d& u = std::get<Eigen::Vector3d>(n.values.at(r.a));
          const Eigen::Vector3d& v = std::get<Eigen::Vector3d>(n.parent->values.at(r.b));
          if (std::abs(u.dot(v)) > 1e-9) {
            fail(n.line, label,
                 attr_quote(n, r.a) + " is not perpendicular to the " + angle(n.def->parent) +
                     " '" + r.b + "' = '" + clip(n.parent->raw.at(r.b)) + "' (line " +
                     std::to_string(n.parent->line) + "); allowed: " + rule_text(*n.def, r));
          }
          break;
        }
        case RuleDef::Kind::UniqueAmongSiblings: {
          if (n.parent == nullptr)
            break;
          // One lookup per element (a case of many stems stays linear).
          const auto key = std::make_tuple(n.parent, n.def, r.a, value_key(n.values.at(r.a)));
          const auto [first, inserted] = unique_values_.emplace(key, n.line);
          if (!inserted) {
            fail(n.line, label,
                 attr_quote(n, r.a) + " is already used by the " + angle(n.def->name) +
                     " at line " + std::to_string(first->second) +
                     "; allowed: " + rule_text(*n.def, r));
          }
          break;
        }
      }
    }
  }

  std::string file_;
  const Provenance& prov_;
  // UniqueAmongSiblings: (parent, element, attribute, value) -> line of the first element;
  // filled as the (const) checks visit the elements in file order.
  mutable std::map<std::tuple<const Node*, const ElementDef*, std::string, std::string>, int>
      unique_values_;
};

// --- --set overrides -----------------------------------------------------------------------

struct KeySegment {
  std::string name;
  bool has_selector = false;
  std::string selector;
};

[[noreturn]] void override_fail(const std::string& file, const std::string& set,
                                const std::string& msg) {
  throw CaseError(file + ": --set " + clip(set) + ": " + msg);
}

std::vector<std::string> stem_like_names(const XMLElement* parent, const std::string& tag) {
  std::vector<std::string> names;
  for (const XMLElement* e = parent->FirstChildElement(tag.c_str()); e != nullptr;
       e = e->NextSiblingElement(tag.c_str())) {
    const char* n = e->Attribute("name");
    names.push_back(n ? n : "(unnamed)");
  }
  return names;
}

void apply_override(XMLDocument& doc, const std::string& file, const std::string& set,
                    Provenance& prov) {
  const std::string usage =
      "expected KEY=VALUE, e.g. solver.rtol=1e-9, stem.segments=40, "
      "stem[NAME].line_load.q=0.004";
  const std::size_t eq = set.find('=');
  if (eq == std::string::npos) {
    throw CaseError(file + ": --set '" + clip(set) + "': malformed override (no '='); " + usage);
  }
  const std::string key = trim(set.substr(0, eq));
  const std::string value = set.substr(eq + 1);
  if (key.empty()) {
    throw CaseError(file + ": --set '" + clip(set) + "': malformed override (empty key); " + usage);
  }

  // Split the key into segments: elem[.elem[SEL]...].attr
  std::vector<KeySegment> segs;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    std::string part =
        key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    KeySegment seg;
    const std::size_t lb = part.find('[');
    if (lb != std::string::npos) {
      if (part.back() != ']' || part.find(']') != part.size() - 1) {
        override_fail(file, set, "malformed key segment '" + clip(part) + "'; " + usage);
      }
      seg.has_selector = true;
      seg.selector = part.substr(lb + 1, part.size() - lb - 2);
      part = part.substr(0, lb);
      if (seg.selector.empty())
        override_fail(file, set, "empty selector in '" + part + "[]'");
    }
    if (part.empty())
      override_fail(file, set, "malformed key (empty segment); " + usage);
    seg.name = part;
    segs.push_back(seg);
    if (dot == std::string::npos)
      break;
    start = dot + 1;
  }
  if (segs.size() < 2) {
    override_fail(file, set, "key '" + clip(key) + "' needs ELEMENT.ATTRIBUTE; " + usage);
  }

  XMLElement* elem = doc.RootElement();
  const ElementDef* def = &root_element();
  std::size_t i = 0;
  if (segs[0].name == def->name && !segs[0].has_selector)
    i = 1;
  for (; i + 1 < segs.size(); ++i) {
    const KeySegment& seg = segs[i];
    const ElementDef* cdef = find_child(*def, seg.name);
    if (cdef == nullptr) {
      const std::vector<std::string> allowed = child_names(*def);
      std::string msg = "unknown element " + angle(clip(seg.name)) + " in " + angle(def->name);
      const std::string guess = closest_name(seg.name, allowed);
      if (!guess.empty())
        msg += "; did you mean " + angle(guess) + "?";
      msg += " (allowed: " + (allowed.empty() ? std::string("none") : join(allowed)) + ")";
      override_fail(file, set, msg);
    }
    XMLElement* target = nullptr;
    if (repeatable(cdef->occurs)) {
      const std::vector<std::string> names = stem_like_names(elem, cdef->name);
      const std::string listed = names.empty() ? "none" : join(names);
      if (seg.has_selector) {
        for (XMLElement* e = elem->FirstChildElement(cdef->name.c_str()); e != nullptr;
             e = e->NextSiblingElement(cdef->name.c_str())) {
          const char* n = e->Attribute("name");
          if (n != nullptr && seg.selector == n) {
            target = e;
            break;
          }
        }
        if (target == nullptr) {
          std::string msg = "no " + angle(cdef->name) + " named '" + clip(seg.selector) + "'";
          const std::string guess = closest_name(seg.selector, names);
          if (!guess.empty())
            msg += "; did you mean '" + guess + "'?";
          override_fail(file, set, msg + " (" + cdef->name + " names: " + listed + ")");
        }
      } else {
        if (names.size() != 1) {
          override_fail(file, set,
                        "the case has " + std::to_string(names.size()) + " " + angle(cdef->name) +
                            " elements (names: " + listed + "); select one with " + cdef->name +
                            "[NAME]." + segs.back().name);
        }
        target = elem->FirstChildElement(cdef->name.c_str());
      }
    } else {
      if (seg.has_selector) {
        override_fail(file, set,
                      angle(cdef->name) + " appears at most once; drop the selector '[" +
                          seg.selector + "]'");
      }
      target = elem->FirstChildElement(cdef->name.c_str());
      if (target == nullptr) {
        target = doc.NewElement(cdef->name.c_str());
        elem->InsertEndChild(target);
        prov.created[target] = set;
      }
    }
    elem = target;
    def = cdef;
  }

  const KeySegment& last = segs.back();
  if (last.has_selector)
    override_fail(file, set, "an attribute takes no selector: '" + clip(key) + "'");
  if (def->find_attr(last.name) == nullptr) {
    std::string msg = "unknown attribute '" + clip(last.name) + "' of " + angle(def->name);
    if (find_child(*def, last.name) != nullptr) {
      msg += "; " + angle(last.name) + " is an element, give one of its attributes (" + key +
             ".ATTRIBUTE)";
    } else {
      const std::string guess = closest_name(last.name, attr_names(*def));
      if (!guess.empty())
        msg += "; did you mean '" + guess + "'?";
    }
    override_fail(file, set, msg + " (allowed: " + join(attr_names(*def)) + ")");
  }
  elem->SetAttribute(last.name.c_str(), value.c_str());
  prov.attr_set[{elem, last.name}] = set;
}

// --- CaseSpec builder ----------------------------------------------------------------------

double real_at(const Node& n, const std::string& a) {
  return std::get<double>(n.values.at(a));
}
long int_at(const Node& n, const std::string& a) {
  return std::get<long>(n.values.at(a));
}
const Eigen::Vector3d& vec_at(const Node& n, const std::string& a) {
  return std::get<Eigen::Vector3d>(n.values.at(a));
}
const Eigen::Vector2d& vec2_at(const Node& n, const std::string& a) {
  return std::get<Eigen::Vector2d>(n.values.at(a));
}
const std::string& str_at(const Node& n, const std::string& a) {
  return std::get<std::string>(n.values.at(a));
}

// A <stem>, or a canopy's template <stem> (`name` "" until each generated stem is named).
StemCaseSpec build_stem(const Node& n, const std::string& name) {
  StemCaseSpec s;
  s.line = n.line;
  mb::RodSpec& r = s.rod;
  r.name = name;
  r.length = real_at(n, "length");
  r.section.diameter = real_at(n, "diameter");
  r.youngs_modulus = real_at(n, "youngs_modulus");
  r.shear_modulus = n.given("shear_modulus")
                        ? real_at(n, "shear_modulus")
                        : r.youngs_modulus / (2.0 * (1.0 + real_at(n, "poisson_ratio")));
  r.density = real_at(n, "density");
  r.segments = static_cast<int>(int_at(n, "segments"));
  r.joints = checked_value_of<mb::JointPlacement>(str_at(n, "joints"));
  r.base = vec_at(n, "base");
  r.direction = vec_at(n, "direction");
  r.damping_time = real_at(n, "damping_time");
  // section: only "circle" exists; the diameter above describes it.
  for (const auto& c : n.children) {
    const std::string& tag = c->def->name;
    if (tag == "line_load") {
      LineLoadSpec l;
      l.q = real_at(*c, "q");
      l.direction = vec_at(*c, "direction");
      s.line_load = l;
    } else if (tag == "tip_load") {
      TipLoadSpec t;
      t.force = vec_at(*c, "force");
      s.tip_load = t;
    } else if (tag == "initial_velocity") {
      InitialVelocitySpec v;
      v.shape = InitialVelocitySpec::Shape::FirstMode;  // the only word of 'shape'
      v.tip_speed = real_at(*c, "tip_speed");
      v.direction = vec_at(*c, "direction");
      s.initial_velocity = v;
    } else if (tag == "coupling") {
      coupling::CouplingOptions& k = s.coupling.options;
      if (c->given("envelope"))
        k.particles.envelope_diameter = real_at(*c, "envelope");
      k.particles.lattice = checked_value_of<coupling::StemLattice>(str_at(*c, "lattice"));
      k.particles.fill = checked_value_of<coupling::StemFill>(str_at(*c, "fill"));
      k.particles.shell_rings = static_cast<int>(int_at(*c, "shell_rings"));
      k.added_mass_coefficient = real_at(*c, "added_mass");
      k.added_mass_filter_time = real_at(*c, "filter_time");
      k.stages = checked_value_of<coupling::StageCoupling>(str_at(*c, "stages"));
      k.hydrostatic = checked_value_of<coupling::StemHydrostatics>(str_at(*c, "hydrostatic"));
      k.density = checked_value_of<coupling::StemDensity>(str_at(*c, "density"));
      k.model = checked_value_of<coupling::StemCouplingModel>(str_at(*c, "model"));
      k.morison.morison.drag_law = checked_value_of<HydrodynamicsSpec::DragLaw>(str_at(*c, "drag"));
      k.morison.morison.cd = real_at(*c, "cd");
      k.morison.morison.ca = real_at(*c, "ca");
      if (c->given("kc"))
        k.morison.kc = real_at(*c, "kc");
      s.coupling.line = c->line;
    }
  }
  return s;
}

// A path given in the case file: absolute as given, relative to the case file's folder.
std::string case_relative_path(const std::string& file, const std::string& given_text) {
  const std::filesystem::path given(given_text);
  return given.is_absolute()
             ? given_text
             : (std::filesystem::path(file).parent_path() / given).lexically_normal().string();
}

HydrodynamicsSpec build_hydrodynamics(const Node& n, const std::string& file) {
  HydrodynamicsSpec h;
  h.fluid_density = real_at(n, "fluid_density");
  h.drag = checked_value_of<HydrodynamicsSpec::DragLaw>(str_at(n, "drag"));
  h.cd = real_at(n, "cd");
  h.cf = real_at(n, "cf");
  h.ca = real_at(n, "ca");
  for (const auto& c : n.children) {
    const std::string& tag = c->def->name;
    if (tag == "waves") {
      WavesSpec w;  // theory: only "stokes2"
      w.height = real_at(*c, "height");
      w.period = real_at(*c, "period");
      w.depth = real_at(*c, "depth");
      w.phase_at = real_at(*c, "phase_at");
      w.phase = real_at(*c, "phase");
      h.waves = w;
    } else if (tag == "current") {
      CurrentSpec cs;
      cs.depth = real_at(*c, "depth");
      cs.speed = real_at(*c, "speed");
      cs.amplitude = real_at(*c, "amplitude");
      cs.period = real_at(*c, "period");
      cs.phase = real_at(*c, "phase");
      cs.direction = vec_at(*c, "direction");
      cs.profile = checked_value_of<CurrentSpec::Profile>(str_at(*c, "profile"));
      cs.exponent = real_at(*c, "exponent");
      h.current = cs;
    } else if (tag == "velocity_record") {
      VelocityRecordSpec r;
      r.file = trim(str_at(*c, "file"));
      r.path = case_relative_path(file, r.file);
      r.depth = real_at(*c, "depth");
      r.direction = vec_at(*c, "direction");
      r.line = c->line;
      h.velocity_record = r;
    }
  }
  return h;
}

// --- fluid scene ---------------------------------------------------------------------------

[[noreturn]] void spec_fail(const std::string& file, int line, const std::string& label,
                            const std::string& msg) {
  throw CaseError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + label +
                  ": " + msg);
}

std::string node_label(const Node& n) {
  std::string label = "<" + n.def->name;
  if (n.given("name"))
    label += " name=\"" + clip(std::get<std::string>(n.values.at("name"))) + "\"";
  label += ">";
  if (n.parent != nullptr && n.parent->parent != nullptr)
    label += " in " + node_label(*n.parent);
  return label;
}

// The line of attribute `a` of `n`; its element's when the attribute is absent or overridden.
int attr_line(const Node& n, const std::string& a) {
  const XMLAttribute* xa = n.xml->FindAttribute(a.c_str());
  return xa != nullptr && xa->GetLineNum() > 0 ? xa->GetLineNum() : n.line;
}

// The template <stem> of a <canopy> (the schema requires exactly one).
const Node& template_of(const Node& canopy) {
  for (const auto& c : canopy.children) {
    if (c->def->name == "stem")
      return *c;
  }
  throw std::logic_error("casefile: a <canopy> without its template <stem>");
}

// The <stem> nodes of a case: each explicit one and each canopy's template.
std::vector<const Node*> stem_nodes_of(const Node& root) {
  std::vector<const Node*> out;
  for (const auto& c : root.children) {
    if (c->def->name == "stem")
      out.push_back(c.get());
    else if (c->def->name == "canopy")
      out.push_back(&template_of(*c));
  }
  return out;
}

// A 2D scene lies in the x-z plane: every given vector of the fluid subtree (and the gravity)
// must have y = 0 (directions that must leave the plane are checked by the scene builder).
void check_plane(const Node& n, const std::string& file) {
  for (const AttrDef& a : n.def->attrs) {
    if (a.type != AttrType::Vector3 || !n.given(a.name))
      continue;
    if (n.def->name == "boundary_cylinder" && a.name == "axis")
      continue;
    const Eigen::Vector3d& v = std::get<Eigen::Vector3d>(n.values.at(a.name));
    if (v.y() != 0.0) {
      const XMLAttribute* xa = n.xml->FindAttribute(a.name.c_str());
      const int line = xa != nullptr && xa->GetLineNum() > 0 ? xa->GetLineNum() : n.line;
      spec_fail(file, line, node_label(n),
                "attribute '" + a.name + "' = '" + clip(n.raw.at(a.name)) +
                    "' has y = " + format_real(v.y()) +
                    "; a 2D fluid scene (dimension=\"2\") lies in the x-z plane; allowed: "
                    "\"x 0 z\"");
    }
  }
  for (const auto& c : n.children)
    check_plane(*c, file);
}

bool flag_at(const Node& n, const std::string& a) {
  return checked_value_of<bool>(std::get<std::string>(n.values.at(a)));
}

template <class T>
std::optional<T> optional_real(const Node& n, const std::string& a) {
  if (!n.given(a))
    return std::nullopt;
  return static_cast<T>(std::get<double>(n.values.at(a)));
}

// The JONSWAP sea of a <wavemaker wave="jonswap"> or a <wave_window source="jonswap">.
hydro::JonswapSpec jonswap_of(const Node& n) {
  hydro::JonswapSpec j;
  j.hs = real_at(n, "hs");
  j.tp = real_at(n, "tp");
  j.gamma = real_at(n, "gamma");
  j.seed = static_cast<std::uint64_t>(int_at(n, "seed"));
  j.components = static_cast<int>(int_at(n, "components"));
  return j;
}

sph::FluidSceneSpec build_fluid(const Node& n, const std::string& file) {
  sph::FluidSceneSpec f;
  f.file = file;
  f.line = n.line;
  f.dimension = static_cast<int>(std::get<long>(n.values.at("dimension")));
  f.dp = std::get<double>(n.values.at("dp"));
  const auto word = [&](const char* a) { return std::get<std::string>(n.values.at(a)); };
  const auto real = [&](const char* a) { return std::get<double>(n.values.at(a)); };
  f.kernel = checked_value_of<sph::Kernel>(word("kernel"));
  f.coefh = real("coefh");
  f.rho0 = real("rho0");
  f.gamma = real("gamma");
  f.coefsound = real("coefsound");
  f.c0 = optional_real<double>(n, "c0");
  f.h_swl = optional_real<double>(n, "h_swl");
  f.viscosity = checked_value_of<sph::Viscosity>(word("viscosity"));
  f.alpha = real("alpha");
  f.nu = real("nu");
  f.turbulence = checked_value_of<sph::Turbulence>(word("turbulence"));
  f.diffusion = checked_value_of<sph::DensityDiffusion>(word("diffusion"));
  f.delta = real("delta");
  f.scheme = checked_value_of<sph::TimeScheme>(word("scheme"));
  f.verlet_euler_every = static_cast<int>(std::get<long>(n.values.at("verlet_euler_every")));
  f.cfl = real("cfl");
  f.boundary = checked_value_of<sph::BoundaryMethod>(word("boundary"));
  f.deterministic = checked_value_of<bool>(word("deterministic"));
  f.neighbour_skin = real("neighbour_skin");
  for (const auto& c : n.children) {
    const std::string& tag = c->def->name;
    const std::string name = c->given("name") ? str_at(*c, "name") : std::string();
    if (tag == "domain") {
      f.domain_lo = vec_at(*c, "lo");
      f.domain_hi = vec_at(*c, "hi");
      const auto periodic = checked_value_of<sph::PeriodicAxes>(str_at(*c, "periodic"));
      f.periodic_x = sph::wraps_x(periodic);
      f.periodic_y = sph::wraps_y(periodic);
      f.outflow = checked_value_of<sph::Outflow>(str_at(*c, "outflow"));
      f.max_removed_fraction = real_at(*c, "max_removed_fraction");
      f.domain_line = c->line;
    } else if (tag == "fluid_box") {
      sph::FluidBoxSpec b;
      b.name = name;
      b.lo = vec_at(*c, "lo");
      b.hi = vec_at(*c, "hi");
      b.velocity = vec_at(*c, "velocity");
      b.hydrostatic = flag_at(*c, "hydrostatic");
      b.surface = optional_real<double>(*c, "surface");
      b.line = c->line;
      f.fluid_boxes.push_back(b);
    } else if (tag == "tank") {
      sph::TankSpec t;
      t.name = name;
      t.lo = vec_at(*c, "lo");
      t.hi = vec_at(*c, "hi");
      t.layers = static_cast<int>(int_at(*c, "layers"));
      t.line = c->line;
      f.tanks.push_back(t);
    } else if (tag == "boundary_box") {
      sph::BoundaryBoxSpec b;
      b.name = name;
      b.lo = vec_at(*c, "lo");
      b.hi = vec_at(*c, "hi");
      b.line = c->line;
      f.boundary_boxes.push_back(b);
    } else if (tag == "boundary_cylinder") {
      sph::BoundaryCylinderSpec b;
      b.name = name;
      b.base = vec_at(*c, "base");
      if (c->given("axis"))
        b.axis = vec_at(*c, "axis");
      b.radius = real_at(*c, "radius");
      b.length = optional_real<double>(*c, "length");
      b.filled = flag_at(*c, "filled");
      b.layers = static_cast<int>(int_at(*c, "layers"));
      b.line = c->line;
      f.cylinders.push_back(b);
    } else if (tag == "gauge") {
      sph::GaugeSceneSpec g;
      g.name = name;
      g.quantity = checked_value_of<sph::GaugeQuantity>(str_at(*c, "quantity"));
      g.point = vec_at(*c, "point");
      g.interval = real_at(*c, "interval");
      g.line = c->line;
      f.gauges.push_back(g);
    } else if (tag == "nesting_record") {
      sph::NestingRecordSceneSpec r;
      r.name = name;
      r.start = real_at(*c, "start");
      r.end = real_at(*c, "end");
      r.spacing = real_at(*c, "spacing");
      r.y = optional_real<double>(*c, "y");
      r.interval = real_at(*c, "interval");
      r.line = c->line;
      f.nesting_records.push_back(r);
    } else if (tag == "wavemaker") {
      sph::WavemakerSceneSpec w;
      w.wave = checked_value_of<sph::WaveKind>(str_at(*c, "wave"));
      const bool regular = w.wave == sph::WaveKind::Regular;
      const char* needed[2] = {regular ? "height" : "hs", regular ? "period" : "tp"};
      for (const char* a : needed) {
        if (!c->given(a)) {
          const AttrDef* d = c->def->find_attr(a);
          spec_fail(file, c->line, node_label(*c),
                    std::string("missing attribute '") + a + "' (" + allowed_text(*d) +
                        "), required with wave=\"" + str_at(*c, "wave") + "\"");
        }
      }
      if (regular) {
        w.order = int_at(*c, "order") == 1 ? hydro::WaveOrder::First : hydro::WaveOrder::Second;
        if (w.order == hydro::WaveOrder::First && c->given("second_order")) {
          spec_fail(file, c->line, node_label(*c),
                    "attribute 'second_order'=\"" + str_at(*c, "second_order") +
                        "\" is not allowed with order=\"1\"; allowed: only with order=\"2\" "
                        "(it chooses the second-order paddle term's theory)");
        }
        w.second_order = checked_value_of<hydro::SecondOrderTheory>(str_at(*c, "second_order"));
        w.height = real_at(*c, "height");
        w.period = real_at(*c, "period");
      } else {
        w.jonswap = jonswap_of(*c);
      }
      w.depth = optional_real<double>(*c, "depth");
      w.ramp_periods = real_at(*c, "ramp_periods");
      w.x = real_at(*c, "x");
      w.layers = static_cast<int>(int_at(*c, "layers"));
      w.record_interval = real_at(*c, "record_interval");
      w.active_absorption = checked_value_of<sph::PaddleAbsorption>(str_at(*c, "absorption")) ==
                            sph::PaddleAbsorption::Active;
      w.absorption_offset = optional_real<double>(*c, "absorption_offset");
      w.absorption_drift_time = real_at(*c, "absorption_drift_time");
      w.line = c->line;
      f.wavemaker = w;
    } else if (tag == "damping_zone") {
      sph::DampingZoneSceneSpec z;
      z.start = real_at(*c, "start");
      z.end = real_at(*c, "end");
      z.beta = real_at(*c, "beta");
      z.line = c->line;
      f.damping_zones.push_back(z);
    } else if (tag == "vegetation_zone") {
      sph::VegetationZoneSceneSpec z;
      z.name = name;
      z.lo = vec_at(*c, "lo");
      z.hi = vec_at(*c, "hi");
      z.diameter = real_at(*c, "diameter");
      z.density = real_at(*c, "density");
      z.drag = checked_value_of<hydro::MorisonParams::DragLaw>(str_at(*c, "drag"));
      z.cd = real_at(*c, "cd");
      z.kc = optional_real<double>(*c, "kc");
      z.ca = real_at(*c, "ca");
      z.line = c->line;
      f.vegetation_zones.push_back(z);
    } else if (tag == "wave_window") {
      sph::WaveWindowSceneSpec w;
      w.source = checked_value_of<sph::WindowSource>(str_at(*c, "source"));
      if (w.source == sph::WindowSource::Jonswap)
        w.jonswap = jonswap_of(*c);
      if (w.source == sph::WindowSource::Record) {
        w.record_path = case_relative_path(file, trim(str_at(*c, "record")));
        w.record_start = real_at(*c, "record_start");
        w.piston_cutoff = optional_real<double>(*c, "piston_cutoff");
      }
      w.order =
          int_at(*c, "order") == 1 ? sph::WindowWaveOrder::Linear : sph::WindowWaveOrder::Second;
      w.height = optional_real<double>(*c, "height").value_or(0.0);
      w.period = optional_real<double>(*c, "period").value_or(0.0);
      w.depth = optional_real<double>(*c, "depth");
      w.phase = real_at(*c, "phase");
      w.x0 = optional_real<double>(*c, "x0");
      w.zone = real_at(*c, "zone");
      w.rate = real_at(*c, "rate");
      w.relax = checked_value_of<sph::WindowRelaxation>(str_at(*c, "relax"));
      w.ends = checked_value_of<sph::WindowEnds>(str_at(*c, "ends"));
      w.start = optional_real<double>(*c, "start");
      w.end = optional_real<double>(*c, "end");
      w.piston_layers = static_cast<int>(int_at(*c, "piston_layers"));
      w.line = c->line;
      f.wave_window = w;
    } else if (tag == "output") {
      f.output.interval = optional_real<double>(*c, "interval");
      f.output.boundary_particles = checked_value_of<sph::SnapshotParticles>(
                                        str_at(*c, "particles")) == sph::SnapshotParticles::All;
      f.output.line = c->line;
    }
  }
  if (f.dimension == 2)
    check_plane(n, file);
  return f;
}

// Stems in a fluid case are coupled to it: 3D only; <coupling> only with a 3D fluid, its
// envelope not smaller than the stem.
// Checked before the fluid is built (a 2D scene's plane check would hide the real problem).
void check_stem_coupling(const Node& root, const std::string& file) {
  const Node* fluid = nullptr;
  for (const auto& c : root.children) {
    if (c->def->name == "fluid")
      fluid = c.get();
  }
  for (const Node* c : stem_nodes_of(root)) {
    const std::string label = node_label(*c);
    if (fluid != nullptr && int_at(*fluid, "dimension") == 2) {
      spec_fail(file, c->line, label,
                "a stem in a 2D fluid scene (<fluid> at line " + std::to_string(fluid->line) +
                    ", attribute 'dimension' = '2') cannot be coupled: the fluid-stem coupling "
                    "is 3D only; allowed: <fluid dimension=\"3\"> with stems, or a 2D fluid "
                    "without <stem>");
    }
    for (const auto& k : c->children) {
      if (k->def->name != "coupling")
        continue;
      if (fluid == nullptr) {
        spec_fail(file, k->line, node_label(*k),
                  "a stem is coupled only to a <fluid> scene, and the case has none; allowed: "
                  "<coupling> in a case with <fluid dimension=\"3\">");
      }
      if (!k->given("envelope"))
        continue;
      const double envelope = real_at(*k, "envelope");
      const double diameter = real_at(*c, "diameter");
      if (envelope < diameter) {
        const XMLAttribute* xa = k->xml->FindAttribute("envelope");
        const int line = xa != nullptr && xa->GetLineNum() > 0 ? xa->GetLineNum() : k->line;
        spec_fail(file, line, node_label(*k),
                  "attribute 'envelope' = '" + clip(k->raw.at("envelope")) +
                      "' m is smaller than the stem's diameter " + format_real(diameter) +
                      " m; allowed: envelope >= diameter (the envelope encloses the stem)");
      }
    }
  }
}

// A derived figure in a message, to `digits` significant digits (the inputs are quoted
// exactly; enough digits to see how far off a value is).
std::string figure(double value, int digits = 4) {
  char shown[32];
  std::snprintf(shown, sizeof shown, "%.*g", digits, value);
  return format_real(std::strtod(shown, nullptr));
}

// Most output frames a run may write (end_time / interval): a tiny interval would write one
// frame per step and never get on.
constexpr double kMaxOutputFrames = 1e6;

void check_frame_count(const std::string& file, int line, const std::string& label,
                       const std::string& attr, const std::string& raw, double interval,
                       double end_time) {
  const double frames = end_time / interval;
  if (frames <= kMaxOutputFrames)
    return;
  spec_fail(file, line, label,
            "attribute '" + attr + "' = '" + clip(raw) + "' s gives " + figure(frames, 3) +
                " output frames over end_time = " + format_real(end_time) +
                " s, more than the limit of " + format_real(kMaxOutputFrames) +
                "; allowed: " + attr + " >= end_time / " + format_real(kMaxOutputFrames) + " = " +
                format_real(end_time / kMaxOutputFrames) + " s");
}

// A stem's derived figures (segment length, section, mass, stiffness, inertia) must stay within
// [kDerivedMin, kDerivedMax] in SI units: beyond them the integrator's products (mass times
// acceleration, stiffness times angle) overflow or underflow (length="1e308" gives segments of
// 5e306 m and an infinite mass; diameter="1e-100" a second moment of 0, a singular system).
constexpr double kDerivedMin = 1e-200;
constexpr double kDerivedMax = 1e200;

void check_stem_figures(const Node& n, const StemCaseSpec& s, const std::string& file) {
  const mb::RodSpec& r = s.rod;
  constexpr double kPi = 3.14159265358979323846;
  const double l = r.length / r.segments;
  const double d = r.section.diameter;
  const double area = kPi * d * d / 4.0;
  const double second_moment = kPi * d * d * d * d / 64.0;
  const double mass = r.density * area * l;
  const double bending = r.youngs_modulus * second_moment / l;
  const double torsion = r.shear_modulus * 2.0 * second_moment / l;
  const double inertia = mass * (d * d / 16.0 + l * l / 12.0);
  const std::string g = n.given("shear_modulus") ? "shear_modulus" : "poisson_ratio";
  struct Figure {
    const char* what;
    const char* unit;
    double value;
    std::vector<std::string> from;
  };
  const std::vector<Figure> figures = {
      {"segment length length/segments", "m", l, {"length", "segments"}},
      {"section area", "m^2", area, {"diameter"}},
      {"section second moment", "m^4", second_moment, {"diameter"}},
      {"segment mass", "kg", mass, {"density", "diameter", "length", "segments"}},
      {"bending stiffness E I / l",
       "N m",
       bending,
       {"youngs_modulus", "diameter", "length", "segments"}},
      {"torsion stiffness G J / l", "N m", torsion, {g, "diameter", "length", "segments"}},
      {"segment moment of inertia",
       "kg m^2",
       inertia,
       {"density", "diameter", "length", "segments"}},
  };
  for (const Figure& f : figures) {
    if (f.value >= kDerivedMin && f.value <= kDerivedMax)
      continue;
    // Blame the most extreme of the attributes it comes from (the largest |log10|).
    std::string worst = f.from.front();
    double worst_size = -1.0;
    for (const std::string& a : f.from) {
      const Value& v = n.values.at(a);
      const double x = std::holds_alternative<long>(v) ? static_cast<double>(std::get<long>(v))
                                                       : std::get<double>(v);
      const double size = x != 0.0 ? std::abs(std::log10(std::abs(x))) : 0.0;
      if (size > worst_size) {
        worst = a;
        worst_size = size;
      }
    }
    const XMLAttribute* xa = n.xml->FindAttribute(worst.c_str());
    const int line = xa != nullptr && xa->GetLineNum() > 0 ? xa->GetLineNum() : n.line;
    spec_fail(file, line, node_label(n),
              "attribute '" + worst + "' = '" + clip(n.raw.at(worst)) + "' gives a " + f.what +
                  " of " + format_real(f.value) + " " + f.unit + ", outside [" +
                  format_real(kDerivedMin) + ", " + format_real(kDerivedMax) +
                  "]; allowed: values whose segment length, section, mass, stiffness and "
                  "inertia lie in [" +
                  format_real(kDerivedMin) + ", " + format_real(kDerivedMax) + "] (SI units)");
  }
}

// A coupled stem, with its envelope, must lie inside the fluid's <domain> on every
// non-periodic axis: its particles would leave the domain at step 0.
void check_stem_in_domain(const Node& stem, const StemCaseSpec& s, const Node& domain,
                          const std::string& file) {
  const Eigen::Vector3d lo = vec_at(domain, "lo");
  const Eigen::Vector3d hi = vec_at(domain, "hi");
  const auto periodic = checked_value_of<sph::PeriodicAxes>(str_at(domain, "periodic"));
  const bool wraps[3] = {sph::wraps_x(periodic), sph::wraps_y(periodic), false};
  const Eigen::Vector3d base = s.rod.base;
  const Eigen::Vector3d tip = base + s.rod.length * s.rod.direction;
  const double radius =
      0.5 * std::max(s.rod.section.diameter, s.coupling.options.particles.envelope_diameter);
  const char* axis = "xyz";
  for (int k = 0; k < 3; ++k) {
    if (wraps[k])
      continue;
    const double reach =
        radius * std::sqrt(std::max(0.0, 1.0 - s.rod.direction[k] * s.rod.direction[k]));
    const bool base_out = base[k] - reach < lo[k] || base[k] + reach > hi[k];
    const bool tip_out = tip[k] - reach < lo[k] || tip[k] + reach > hi[k];
    if (!base_out && !tip_out)
      continue;
    const std::string attr = base_out ? "base" : "length";
    const double at = base_out ? base[k] : tip[k];
    // A generated stem: its canopy's region put it there.
    const std::string cause = s.canopy.empty()
                                  ? "attribute '" + attr + "' = '" + clip(stem.raw.at(attr)) + "'"
                                  : "the canopy's region (base " + format_real(base.x()) + " " +
                                        format_real(base.y()) + " " + format_real(base.z()) + " m)";
    spec_fail(file, s.canopy.empty() ? attr_line(stem, attr) : stem.parent->line, stem_label(s),
              cause + " puts the coupled stem's " + (base_out ? "base" : "tip") + " at " + axis[k] +
                  " = " + format_real(at) + " m (envelope radius " + format_real(radius) +
                  " m), outside the fluid <domain> "
                  "(line " +
                  std::to_string(domain.line) + ") " + axis[k] + " from " + format_real(lo[k]) +
                  " to " + format_real(hi[k]) +
                  " m; allowed: a stem whose base, tip and envelope lie inside the domain");
  }
}

// The names of the generated stems of a canopy of `count`: NAME_000, NAME_001, ... (as many
// digits as the largest index needs, at least three).
std::string generated_stem_name(const std::string& canopy, std::size_t index, std::size_t count) {
  constexpr std::size_t kMinDigits = 3;
  const std::size_t digits = std::max(kMinDigits, std::to_string(count > 0 ? count - 1 : 0).size());
  std::string number = std::to_string(index);
  number.insert(0, digits - std::min(digits, number.size()), '0');
  return canopy + "_" + number;
}

// A canopy's table is DIR/<name>.csv: a name that another output file of a run has the form of
// (<stem>_tip.csv, <stem>_coupling.csv, gauge_<name>.csv, paddle.csv, piston_<side>.csv,
// docs/OUTPUT.md) could overwrite it.
void check_table_name(const Node& canopy, const std::string& file) {
  const std::string& name = str_at(canopy, "name");
  const auto ends_with = [&name](const std::string& tail) {
    return name.size() >= tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  const bool taken = ends_with("_tip") || ends_with("_coupling") || name.rfind("gauge_", 0) == 0 ||
                     name.rfind("piston_", 0) == 0 || name == "paddle";
  if (!taken)
    return;
  spec_fail(file, attr_line(canopy, "name"), node_label(canopy),
            "attribute 'name' = '" + clip(canopy.raw.at("name")) + "' would name its table " +
                clip(name) +
                ".csv, the form of another output file; allowed: a name not "
                "ending in _tip or _coupling, not starting with gauge_ or piston_, and not "
                "paddle (<stem>_tip.csv, <stem>_coupling.csv, gauge_NAME.csv, piston_SIDE.csv, "
                "paddle.csv)");
}

// A <canopy>: its template's figures and the layout's checked (overlap, room, count before
// anything is allocated), its stems generated (casefile/canopy_layout.hpp) and appended to
// spec.stems (stem_nodes: the template for each) and its CanopySpec to spec.canopies.
void build_canopy(const Node& n, const std::string& file, CaseSpec& spec,
                  std::vector<const Node*>& stem_nodes) {
  const Node& tmpl = template_of(n);
  const std::string label = node_label(n);
  CanopySpec c;
  c.name = str_at(n, "name");
  c.line = n.line;
  check_table_name(n, file);
  StemCaseSpec stem = build_stem(tmpl, "");
  stem.canopy = c.name;
  check_stem_figures(tmpl, stem, file);

  CanopyLayoutSpec& layout = c.layout;
  layout.lo = vec2_at(n, "lo");
  layout.hi = vec2_at(n, "hi");
  layout.arrangement = checked_value_of<CanopyArrangement>(str_at(n, "arrangement"));
  layout.diameter = stem.rod.section.diameter;
  layout.min_gap = real_at(n, "min_gap");
  layout.seed = static_cast<std::uint64_t>(int_at(n, "seed"));
  const char* axis = "xy";
  for (int k = 0; k < 2; ++k) {
    if (layout.hi[k] > layout.lo[k])
      continue;
    spec_fail(file, attr_line(n, "hi"), label,
              "attribute 'hi' = '" + clip(n.raw.at("hi")) + "' is not above 'lo' = '" +
                  clip(n.raw.at("lo")) + "' in " + axis[k] +
                  ": the region has zero area; allowed: hi > lo in x and in y");
  }
  if (n.given("density")) {
    c.density = real_at(n, "density");
    layout.spacing = 1.0 / std::sqrt(*c.density);
  } else {
    layout.spacing = real_at(n, "spacing");
  }
  const std::string given = c.density ? "density" : "spacing";
  const std::string quote =
      "attribute '" + given + "' = '" + clip(n.raw.at(given)) + "' " + (c.density ? "1/m^2" : "m");
  const std::string diameter = "the stem diameter " + format_real(layout.diameter) +
                               " m (<stem> at line " + std::to_string(tmpl.line) + ")";
  const double area = c.area();
  const double asked = 1.0 / (layout.spacing * layout.spacing);  // [1/m^2]
  const double max_density = canopy_max_density(layout);
  const bool random = layout.arrangement == CanopyArrangement::Random;
  if (random && asked > max_density) {
    spec_fail(file, attr_line(n, given), label,
              quote + " asks for " + figure(asked) + " stems per m^2, more than fit: " + diameter +
                  " with surfaces min_gap = " + format_real(layout.min_gap) +
                  " m apart pack at most " + figure(max_density) +
                  " per m^2 (hexagonal packing), random placement about " +
                  figure(kRandomJammingFraction * max_density) + "; allowed: density < " +
                  figure(kRandomJammingFraction * max_density) + " 1/m^2");
  }
  if (!random && !(layout.spacing > layout.diameter)) {
    spec_fail(file, attr_line(n, given), label,
              quote +
                  (c.density ? " gives a lattice spacing 1/sqrt(density) = " +
                                   figure(layout.spacing) + " m, not larger than "
                             : " is not larger than ") +
                  diameter + ": neighbouring stems would overlap; allowed: " +
                  (c.density ? "density < 1/diameter^2 = " + figure(max_density) + " 1/m^2"
                             : "spacing > " + format_real(layout.diameter) + " m"));
  }
  const double count = canopy_stem_count(layout);
  if (count > kMaxCanopyStems) {
    spec_fail(file, attr_line(n, given), label,
              quote + " over the region's " + figure(area) + " m^2 asks for " + format_real(count) +
                  " stems, more than the limit of " + format_real(kMaxCanopyStems) +
                  " per canopy; allowed: at most " + format_real(kMaxCanopyStems) +
                  " stems (a lower density, a larger spacing, a "
                  "smaller region or several canopies)");
  }
  if (count < 1.0) {
    spec_fail(file, attr_line(n, given), label,
              quote + " over the region's " + figure(area) + " m^2 gives round(" + figure(asked) +
                  " * " + figure(area) + ") = 0 stems; allowed: density * area >= 0.5");
  }
  const std::vector<Eigen::Vector2d> positions = canopy_positions(layout);
  if (static_cast<double>(positions.size()) < count) {
    spec_fail(file, attr_line(n, given), label,
              "arrangement 'random' placed " + std::to_string(positions.size()) + " of the " +
                  format_real(count) + " stems asked (" + quote + ", " + figure(asked) +
                  " per m^2 over " + figure(area) + " m^2) before a stem found no room in " +
                  std::to_string(kRandomAttemptsPerStem) + " tries; " + diameter +
                  " with surfaces min_gap = " + format_real(layout.min_gap) +
                  " m apart fit at most " + figure(max_density) +
                  " per m^2 (hexagonal packing), random placement about " +
                  figure(kRandomJammingFraction * max_density) + " (" +
                  format_real(std::floor(kRandomJammingFraction * max_density * area)) +
                  " stems here); allowed: a lower density, a smaller min_gap or a larger region");
  }
  c.first_stem = spec.stems.size();
  c.stems = positions.size();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    StemCaseSpec s = stem;
    s.rod.name = generated_stem_name(c.name, i, positions.size());
    s.rod.base.x() = positions[i].x();
    s.rod.base.y() = positions[i].y();
    spec.stems.push_back(std::move(s));
    stem_nodes.push_back(&tmpl);
  }
  spec.canopies.push_back(std::move(c));
}

// Every stem's name, explicit or generated, names one stem (its output files).
void check_unique_stem_names(const CaseSpec& spec, const std::string& file) {
  std::map<std::string, const StemCaseSpec*> seen;
  for (const StemCaseSpec& s : spec.stems) {
    const auto [at, inserted] = seen.emplace(s.rod.name, &s);
    if (inserted)
      continue;
    const StemCaseSpec& first = *at->second;
    // The stems of one canopy differ; a generated name meets an explicit stem or another
    // canopy's stem. Blame the canopy (its name chose the generated one).
    const StemCaseSpec& generated = s.canopy.empty() ? first : s;
    const StemCaseSpec& other = &generated == &s ? first : s;
    int canopy_line = 0;
    for (const CanopySpec& c : spec.canopies) {
      if (c.name == generated.canopy)
        canopy_line = c.line;
    }
    spec_fail(file, canopy_line, "<canopy name=\"" + generated.canopy + "\">",
              "its generated stem '" + s.rod.name + "' has the name of " + stem_label(other) +
                  " at line " + std::to_string(other.line) +
                  "; allowed: stem names unique among the <stem>s and the canopies' generated "
                  "stems (NAME_000, NAME_001, ...): rename the canopy or the stem");
  }
}

CaseSpec build_case(const Node& root, const std::string& file) {
  check_stem_coupling(root, file);
  CaseSpec spec;
  spec.file = file;
  spec.name = str_at(root, "name");
  std::vector<const Node*> stem_nodes;  // the <stem> of each of spec.stems (a canopy's template)
  for (const auto& c : root.children) {
    const std::string& tag = c->def->name;
    if (tag == "gravity") {
      GravitySpec g;
      g.acceleration = vec_at(*c, "acceleration");
      spec.gravity = g;
    } else if (tag == "buoyancy") {
      BuoyancySpec b;
      b.fluid_density = real_at(*c, "fluid_density");
      spec.buoyancy = b;
    } else if (tag == "solver") {
      spec.solver.rtol = real_at(*c, "rtol");
      spec.solver.atol = real_at(*c, "atol");
      spec.solver.max_order = static_cast<int>(int_at(*c, "max_order"));
      spec.solver.max_steps = int_at(*c, "max_steps");
    } else if (tag == "run") {
      spec.run.mode = checked_value_of<RunSpec::Mode>(str_at(*c, "mode"));
      spec.run.end_time = real_at(*c, "end_time");
      spec.run.output_interval = real_at(*c, "output_interval");
      spec.run.static_tolerance = real_at(*c, "tolerance");
      spec.run.checkpoint_interval = optional_real<double>(*c, "checkpoint_interval");
      spec.run.checkpoint_wall_interval = optional_real<double>(*c, "checkpoint_wall_interval");
      spec.run_line = c->line;
    } else if (tag == "stem") {
      spec.stems.push_back(build_stem(*c, str_at(*c, "name")));
      stem_nodes.push_back(c.get());
      check_stem_figures(*c, spec.stems.back(), file);
    } else if (tag == "canopy") {
      build_canopy(*c, file, spec, stem_nodes);
    } else if (tag == "hydrodynamics") {
      spec.hydrodynamics = build_hydrodynamics(*c, file);
    } else if (tag == "fluid") {
      spec.fluid = build_fluid(*c, file);
    }
  }
  for (const auto& c : root.children) {
    if (c->def->name == "run") {
      check_frame_count(file, c->line, "<run>", "output_interval", c->raw.at("output_interval"),
                        spec.run.output_interval, spec.run.end_time);
    }
    if (c->def->name != "fluid")
      continue;
    const Node* domain = nullptr;
    for (const auto& f : c->children) {
      if (f->def->name == "domain")
        domain = f.get();
      if (f->def->name == "output" && f->given("interval")) {
        check_frame_count(file, f->line, "<output> in <fluid>", "interval", f->raw.at("interval"),
                          *spec.fluid->output.interval, spec.run.end_time);
      }
    }
    for (std::size_t k = 0; domain != nullptr && k < spec.stems.size(); ++k)
      check_stem_in_domain(*stem_nodes[k], spec.stems[k], *domain, file);
  }
  check_unique_stem_names(spec, file);
  if (spec.fluid) {
    if (spec.fluid->dimension == 2 && spec.gravity) {
      for (const auto& c : root.children) {
        if (c->def->name == "gravity")
          check_plane(*c, file);
      }
    }
    if (spec.gravity)
      spec.fluid->gravity = spec.gravity->acceleration;
    if (spec.run.mode == RunSpec::Mode::Static) {
      spec_fail(file, spec.run_line, "<run>",
                "attribute 'mode' = 'static' is not possible with a <fluid> scene (line " +
                    std::to_string(spec.fluid->line) + "); allowed: mode=\"dynamic\"");
    }
  }
  return spec;
}

// --- the raw text: what tinyxml2 does not report, or reports as a bare code ---------------

// The line of byte offset `pos` (counted only when a message needs it).
int line_of(const std::string& text, std::size_t pos) {
  return 1 + static_cast<int>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

struct RawAttr {
  std::string name;
  std::size_t at = 0;              // offset of the name
  std::size_t begin = 0, end = 0;  // the value, between the quotes
};
struct RawTag {
  std::string name;
  std::size_t at = 0;
  std::vector<RawAttr> attrs;
};

// The start tags of the text with their attributes, by a lenient scan in one pass (comments,
// CDATA, declarations and end tags skipped; a malformed tag ends at its first bad character).
std::vector<RawTag> scan_tags(const std::string& x) {
  std::vector<RawTag> tags;
  const std::size_t n = x.size();
  auto skip_to = [&](std::size_t from, const char* end) {
    const std::size_t at = x.find(end, from);
    return at == std::string::npos ? n : at + std::strlen(end);
  };
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  std::size_t i = 0;
  while ((i = x.find('<', i)) != std::string::npos) {
    if (x.compare(i, 4, "<!--") == 0) {
      i = skip_to(i + 4, "-->");
    } else if (x.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_to(i + 9, "]]>");
    } else if (x.compare(i, 2, "<?") == 0) {
      i = skip_to(i + 2, "?>");
    } else if (x.compare(i, 2, "<!") == 0 || x.compare(i, 2, "</") == 0) {
      i = skip_to(i + 2, ">");
    } else {
      RawTag tag;
      tag.at = i++;
      while (i < n && !space(x[i]) && x[i] != '>' && x[i] != '/' && x[i] != '<')
        tag.name += x[i++];
      while (i < n) {
        while (i < n && space(x[i]))
          ++i;
        if (i >= n || x[i] == '>' || x[i] == '/' || x[i] == '<')
          break;
        RawAttr a;
        a.at = i;
        while (i < n && !space(x[i]) && x[i] != '=' && x[i] != '>' && x[i] != '/' && x[i] != '<')
          a.name += x[i++];
        while (i < n && space(x[i]))
          ++i;
        if (i >= n || x[i] != '=')
          break;
        ++i;
        while (i < n && space(x[i]))
          ++i;
        if (i >= n || (x[i] != '"' && x[i] != '\''))
          break;
        const std::size_t close = x.find(x[i], i + 1);
        if (close == std::string::npos)
          break;
        a.begin = i + 1;
        a.end = close;
        i = close + 1;
        tag.attrs.push_back(a);
      }
      tags.push_back(std::move(tag));
    }
  }
  return tags;
}

// "attribute 'segments' in <stem>" for the value holding byte `pos`, "" when none does.
std::string attribute_at(const std::vector<RawTag>& tags, std::size_t pos) {
  for (const RawTag& t : tags) {
    for (const RawAttr& a : t.attrs) {
      if (a.begin <= pos && pos < a.end)
        return "attribute '" + clip(a.name) + "' of <" + clip(t.name) + ">: ";
    }
  }
  return "";
}

// Refuses text that is not UTF-8 (UTF-16/32 byte-order marks), NUL bytes and character
// references to NUL (&#0;, &#x0;), which tinyxml2 would decode into a value cut short there
// (segments="4&#0;0" would read as 4).
void check_raw_text(const std::string& xml, const std::string& file) {
  const auto starts = [&](const char* mark, std::size_t len) {
    return xml.size() >= len && xml.compare(0, len, mark, len) == 0;
  };
  const char* encoding = starts("\xFF\xFE\0\0", 4) || starts("\0\0\xFE\xFF", 4) ? "UTF-32"
                         : starts("\xFF\xFE", 2) || starts("\xFE\xFF", 2)       ? "UTF-16"
                                                                                : nullptr;
  if (encoding != nullptr) {
    throw CaseError(file + ": the file is " + encoding +
                    " encoded (its byte-order mark says so); allowed: UTF-8 (or ASCII) text, "
                    "e.g. iconv -f " +
                    encoding + " -t UTF-8");
  }
  const std::size_t nul = xml.find('\0');
  if (nul != std::string::npos) {
    throw CaseError(file + ":" + std::to_string(line_of(xml, nul)) + ": " +
                    attribute_at(scan_tags(xml), nul) + "a NUL byte (character 0) at byte " +
                    std::to_string(nul) +
                    "; allowed: UTF-8 text without NUL bytes (a file with NUL bytes is "
                    "binary, or UTF-16 without a byte-order mark)");
  }
  for (std::size_t i = xml.find("&#"); i != std::string::npos; i = xml.find("&#", i + 2)) {
    std::size_t k = i + 2;
    const bool hex = k < xml.size() && (xml[k] == 'x' || xml[k] == 'X');
    if (hex)
      ++k;
    const std::size_t digits = k;
    while (k < xml.size() && xml[k] == '0')
      ++k;
    if (k > digits && k < xml.size() && xml[k] == ';') {
      throw CaseError(file + ":" + std::to_string(line_of(xml, i)) + ": " +
                      attribute_at(scan_tags(xml), i) + "character reference '" +
                      xml.substr(i, k + 1 - i) +
                      "' to the NUL character (a value would be cut short there); allowed: "
                      "references to characters 1 to 0x10FFFF");
    }
  }
}

// What a tinyxml2 error code means for the user; an attribute given twice is named.
std::string explain_xml_error(const XMLDocument& doc, const std::string& xml, int& line) {
  switch (doc.ErrorID()) {
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE: {
      for (const RawTag& t : scan_tags(xml)) {
        for (std::size_t a = 0; a < t.attrs.size(); ++a) {
          for (std::size_t b = 0; b < a; ++b) {
            if (t.attrs[a].name == t.attrs[b].name) {
              line = line_of(xml, t.attrs[a].at);
              return "attribute '" + clip(t.attrs[a].name) + "' is given twice in <" +
                     clip(t.name) + "> (first at line " +
                     std::to_string(line_of(xml, t.attrs[b].at)) +
                     "); allowed: each attribute at most once per element";
            }
          }
        }
      }
      return "malformed attribute (a value without quotes, a missing '=', or an attribute "
             "given twice); allowed: name=\"value\", each attribute at most once per element";
    }
    case tinyxml2::XML_ERROR_PARSING_ELEMENT:
      return "malformed element (a tag not closed by '>', or a name with characters not "
             "allowed)";
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT:
      return "an end tag that does not match the element open there (or an element never "
             "closed)";
    case tinyxml2::XML_ERROR_PARSING_TEXT:
      return "malformed text (a '<' or '&' that starts no tag or reference; write &lt; or "
             "&amp;)";
    case tinyxml2::XML_ERROR_PARSING_COMMENT:
      return "a comment '<!--' not closed by '-->'";
    case tinyxml2::XML_ERROR_PARSING_DECLARATION:
      return "a malformed declaration '<?...?>'";
    case tinyxml2::XML_ERROR_PARSING_CDATA:
      return "a CDATA section '<![CDATA[' not closed by ']]>'";
    case tinyxml2::XML_ERROR_PARSING_UNKNOWN:
      return "a malformed '<!...>' construct";
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT:
      return "no element in the file";
    case tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED:
      return "elements nested more than " + std::to_string(TINYXML2_MAX_ELEMENT_DEPTH) +
             " deep; allowed: the nesting of docs/FORMAT.md (elements at most 2 levels below "
             "<kelp>)";
    default:
      return "malformed XML";
  }
}

}  // namespace

CaseSpec parse_case_string(const std::string& xml, const std::string& display_name,
                           const std::vector<std::string>& overrides) {
  XMLDocument doc;
  if (trim(xml).empty()) {
    throw CaseError(display_name + ": empty case file; expected a <" + root_element().name +
                    "> root element");
  }
  check_raw_text(xml, display_name);
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    int line = doc.ErrorLineNum();
    const std::string what = explain_xml_error(doc, xml, line);
    throw CaseError(display_name + ": XML syntax error" +
                    (line > 0 ? " at line " + std::to_string(line) : std::string()) + ": " + what +
                    " (tinyxml2: " + doc.ErrorIDToName(doc.ErrorID()) + ")");
  }
  XMLElement* root = doc.RootElement();
  if (root == nullptr) {
    throw CaseError(display_name + ": no root element; expected <" + root_element().name + ">");
  }
  if (root->Name() != root_element().name) {
    throw CaseError(display_name + ":" + std::to_string(root->GetLineNum()) +
                    ": root element is <" + clip(root->Name()) + ">; allowed: <" +
                    root_element().name + ">");
  }
  if (const XMLElement* second = root->NextSiblingElement()) {
    throw CaseError(display_name + ":" + std::to_string(second->GetLineNum()) +
                    ": second top-level element <" + clip(second->Name()) +
                    "> after the root; allowed: a single <" + root_element().name +
                    "> root element");
  }

  Provenance prov;
  for (const std::string& set : overrides)
    apply_override(doc, display_name, set, prov);

  Validator validator(display_name, prov);
  const std::unique_ptr<Node> tree = validator.validate(root_element(), root, nullptr);
  CaseSpec spec = build_case(*tree, display_name);
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  spec.effective_text = printer.CStr();
  return spec;
}

CaseSpec parse_case_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::string text;
  const std::string problem = hydro::read_regular_file(path, kMaxCaseFileBytes, "case file", text);
  if (!problem.empty())
    throw CaseError(path + ": " + problem);
  return parse_case_string(text, path, overrides);
}

}  // namespace kelp::casefile
