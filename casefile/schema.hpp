// The case-file schema: one table of elements, attributes (type, unit, required/default,
// range, allowed words, doc text) and cross-attribute rules. The parser validates against it,
// the error messages quote it and the format reference (docs/FORMAT.md) is rendered from it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace kelp::casefile {

// Value type of an attribute.
enum class AttrType {
  Real,     // one finite real number
  Integer,  // one integer (no fraction, no exponent)
  Vector3,  // three finite reals "x y z"
  Vector2,  // two finite reals "x y" (a point on the bed)
  Word,     // one of a fixed list of words
  Name,     // identifier matching [A-Za-z0-9_-]+ (used in output file names)
  Text,     // free text
};

// Numeric range of a Real or Integer attribute. Bounds are inclusive unless *_open.
struct Range {
  bool has_min = false;
  double min = 0.0;
  bool min_open = false;
  bool has_max = false;
  double max = 0.0;
  bool max_open = false;
};

struct AttrDef {
  std::string name;
  AttrType type = AttrType::Real;
  std::string unit;  // SI unit, e.g. "m", "Pa"; "-" dimensionless; "" for words/names/text
  bool required = false;
  std::string default_text;        // parsed like user input when the attribute is absent; "" = none
  Range range;                     // Real/Integer only
  std::vector<std::string> words;  // Word only
  bool nonzero = false;            // Vector3: the zero vector is an error
  bool normalise = false;          // Vector3: scaled to unit length on parse
  std::string doc;
};

// How often an element may appear inside its parent.
enum class Occurs { OptionalOnce, RequiredOnce, OneOrMore, ZeroOrMore };

// Elements that may appear more than once (selected by name in --set keys).
inline bool repeatable(Occurs occurs) {
  return occurs == Occurs::OneOrMore || occurs == Occurs::ZeroOrMore;
}

// A rule that ties attributes (or elements) together; checked after the attributes parse.
struct RuleDef {
  enum class Kind {
    ExactlyOneOf,           // exactly one of attributes a, b is given
    OnlyWhenWord,           // attribute a may be given only when word attribute b == word
    RequiredWhenWord,       // attribute a must be given when word attribute b == word
    Less,                   // attribute a < attribute b (reals)
    LessOrEqual,            // attribute a <= attribute b (reals)
    RequiresElement,        // one of the elements listed in b (space-separated) in the same parent
    PerpendicularToParent,  // vector a is perpendicular to the parent's vector b
    UniqueAmongSiblings,    // attribute a differs between all siblings of this element name
    ExcludesElement,        // element b must not be present in the same parent
    ExactlyOneChildOf,      // exactly one of the child elements listed in a (space-separated)
    AtMostOneOf,            // attributes a and b are not both given
    AtLeastOneChildOf,      // at least one of the child elements listed in a (space-separated)
  };
  Kind kind;
  std::string a;
  std::string b;
  std::string word;  // OnlyWhenWord, RequiredWhenWord
  std::string why;   // short reason, appended to the error and the docs ("" = none)
};

struct ElementDef {
  std::string name;
  std::string parent;  // name of the parent element; "" for the root
  Occurs occurs = Occurs::OptionalOnce;
  std::string doc;
  std::vector<AttrDef> attrs;
  std::vector<RuleDef> rules;

  const AttrDef* find_attr(const std::string& attr_name) const;
};

// The schema, in document order (parents before their children).
const std::vector<ElementDef>& schema();

// The root element definition (<kelp>).
const ElementDef& root_element();
// The element called `name` whose parent is `parent`; nullptr when none.
const ElementDef* find_child(const ElementDef& parent, const std::string& name);
// The element definitions allowed directly inside `parent`, in schema order.
std::vector<const ElementDef*> children_of(const ElementDef& parent);
// Any element definition called `name` (first in schema order); nullptr when none.
const ElementDef* find_element_anywhere(const std::string& name);

// Human-readable text of what an attribute accepts, e.g. "real > 0 [m]",
// "integer in [1, 10000]", "one of: hencky, segment_ends".
std::string allowed_text(const AttrDef& attr);
// Just the type/range part, without the unit, e.g. "real > 0".
std::string type_and_range_text(const AttrDef& attr);
// The human-readable text of a rule of element `owner`, phrased as what is allowed, e.g.
// "exactly one of 'shear_modulus' or 'poisson_ratio'", "output_interval <= end_time".
std::string rule_text(const ElementDef& owner, const RuleDef& rule);
// "optional, once" / "required, once" / "one or more" / "any number".
std::string occurs_text(Occurs occurs);

// Spelling helpers for "did you mean": case-insensitive optimal-string-alignment distance,
// and the closest candidate within a length-dependent threshold ("" when none is close). The
// search costs O(length^2) per candidate only for words of at most kMaxSuggestLength
// characters whose length is within the threshold of the candidate's; longer words get none.
constexpr std::size_t kMaxSuggestLength = 64;
int edit_distance(const std::string& a, const std::string& b);
std::string closest_name(const std::string& wrong, const std::vector<std::string>& candidates);

// Text quoted from the case into a message, cut to its first kMaxQuotedChars characters:
// "abc...xyz... (52428800 bytes)"; shorter text unchanged.
constexpr std::size_t kMaxQuotedChars = 60;
std::string clip(const std::string& text);

// Shortest decimal text that reads back to exactly `value` ("1e-08" -> "1e-08", 0.25 -> "0.25").
std::string format_real(double value);

}  // namespace kelp::casefile
