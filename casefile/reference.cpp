// Renders the case-file format reference (docs/FORMAT.md) from the schema table: one section
// per element with its attribute table and rules, the value syntax, the --set keys and the
// error message format. tests/casefile checks that docs/FORMAT.md equals this text.
#include <cctype>
#include <sstream>

#include "casefile/parser.hpp"
#include "casefile/schema.hpp"

namespace kelp::casefile {

namespace {

std::string code(const std::string& s) {
  return "`" + s + "`";
}

// Markdown outside code spans: an element name "<stem>" would start an HTML tag, so it is
// shown as code; any other '<' or '>' is left alone.
std::string escape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<') {
      std::size_t j = i + 1;
      while (j < s.size() && (std::isalpha(static_cast<unsigned char>(s[j])) || s[j] == '_'))
        ++j;
      if (j > i + 1 && j < s.size() && s[j] == '>') {
        out += code(s.substr(i, j - i + 1));
        i = j;
        continue;
      }
    }
    out += s[i];
  }
  return out;
}

std::string type_name(AttrType t) {
  switch (t) {
    case AttrType::Real:
      return "real";
    case AttrType::Integer:
      return "integer";
    case AttrType::Vector3:
      return "vector";
    case AttrType::Vector2:
      return "vector2";
    case AttrType::Word:
      return "word";
    case AttrType::Name:
      return "name";
    case AttrType::Text:
      return "text";
  }
  return "";
}

// The anchor of an element's section: its name, or, for a second element of the same name
// (a <canopy>'s template <stem>), parent_name.
std::string anchor(const ElementDef& e) {
  return find_element_anywhere(e.name) == &e ? e.name : e.parent + "_" + e.name;
}

// The --set key prefix of an element, e.g. "stem[NAME].line_load" (root: "kelp").
std::string key_prefix(const ElementDef& e, bool with_selector) {
  if (e.parent.empty())
    return e.name;
  std::string prefix;
  const ElementDef* parent = find_element_anywhere(e.parent);
  if (!parent->parent.empty())
    prefix = key_prefix(*parent, with_selector) + ".";
  prefix += e.name;
  if (with_selector && repeatable(e.occurs))
    prefix += "[NAME]";
  return prefix;
}

bool has_multi_ancestor(const ElementDef& e) {
  for (const ElementDef* p = &e; p != nullptr && !p->parent.empty();
       p = find_element_anywhere(p->parent)) {
    if (repeatable(p->occurs))
      return true;
  }
  return false;
}

void tree(std::ostringstream& out, const ElementDef& e, int level = 0) {
  out << std::string(static_cast<std::size_t>(2 * level), ' ') << "- [" << code("<" + e.name + ">")
      << "](#" << anchor(e) << ") — " << occurs_text(e.occurs) << "\n";
  for (const ElementDef* c : children_of(e))
    tree(out, *c, level + 1);
}

}  // namespace

std::string format_reference_markdown() {
  std::ostringstream out;
  out << "# kelp case-file format\n\n"
      << "<!-- Generated from the schema table in casefile/schema.cpp by "
         "kelp::casefile::format_reference_markdown(); do not edit by hand. Regenerate with "
         "`build/casefile/kelp-format-reference > docs/FORMAT.md`. -->\n\n"
      << "A kelp case is one XML file with a single `<kelp>` root element. All quantities are "
         "SI (m, kg, s, N, Pa); options are named words, never integer codes. Everything the "
         "parser accepts is listed here; anything else is an error, reported with the file, "
         "line, element, attribute, offending value and what is allowed. Optional attributes "
         "with a default take that default when absent; nothing else is ever filled in "
         "silently.\n\n";

  out << "## Element tree\n\n";
  tree(out, root_element());
  out << "\n";

  out << "## Values\n\n"
      << "| Type | Syntax |\n|---|---|\n"
      << "| real | one finite decimal number (`strtod` syntax, e.g. `0.25`, `8.2e5`); no units "
         "or other trailing text, no `inf`/`nan`, no hexadecimal |\n"
      << "| integer | decimal digits with optional sign, e.g. `40`; `2.5` or `1e3` are "
         "errors |\n"
      << "| vector | three reals separated by spaces, `\"x y z\"` |\n"
      << "| vector2 | two reals separated by spaces, `\"x y\"` (a point on the bed) |\n"
      << "| word | one of the listed words, exact spelling |\n"
      << "| name | letters, digits, `_` and `-` only (names end up in output file names) |\n"
      << "| text | any text |\n\n"
      << "Leading and trailing spaces around a value are ignored. A range `(a, b]` excludes "
         "`a` and includes `b`.\n\n";

  for (const ElementDef& e : schema()) {
    out << "## <a id=\"" << anchor(e) << "\"></a>" << code("<" + e.name + ">")
        << (anchor(e) == e.name ? "" : " in " + code("<" + e.parent + ">")) << "\n\n";
    if (e.parent.empty()) {
      out << "Where: the root element. How often: " << occurs_text(e.occurs) << ".\n\n";
    } else {
      out << "Where: inside " << code("<" + e.parent + ">")
          << ". How often: " << occurs_text(e.occurs) << ".\n\n";
    }
    out << escape(e.doc) << "\n\n";
    if (!e.attrs.empty()) {
      out << "| Attribute | Type | Unit | Required / default | Allowed | Description |\n"
          << "|---|---|---|---|---|---|\n";
      for (const AttrDef& a : e.attrs) {
        std::string req = a.required ? "required" : "optional";
        if (!a.default_text.empty())
          req = "default " + code(a.default_text);
        for (const RuleDef& r : e.rules) {
          if (r.kind == RuleDef::Kind::ExactlyOneOf && (r.a == a.name || r.b == a.name)) {
            req = "one of " + code(r.a) + " / " + code(r.b);
          }
          if (r.kind == RuleDef::Kind::RequiredWhenWord && r.a == a.name)
            req = "required with " + code(r.b + "=\"" + r.word + "\"");
        }
        out << "| " << code(a.name) << " | " << type_name(a.type) << " | "
            << (a.unit.empty() ? "-" : a.unit) << " | " << req << " | "
            << escape(type_and_range_text(a)) << " | " << escape(a.doc) << " |\n";
      }
      out << "\n";
    }
    if (!e.rules.empty()) {
      out << "Rules:\n\n";
      for (const RuleDef& r : e.rules)
        out << "- " << escape(rule_text(e, r)) << "\n";
      out << "\n";
    }
    const std::vector<const ElementDef*> kids = children_of(e);
    if (!kids.empty()) {
      out << "Child elements:";
      for (std::size_t i = 0; i < kids.size(); ++i) {
        out << (i ? ", " : " ") << "[" << code("<" + kids[i]->name + ">") << "](#"
            << anchor(*kids[i]) << ")";
      }
      out << ".\n\n";
    }
  }

  out << "## Command-line overrides (`--set`)\n\n"
      << "`kelp CASE.xml --set KEY=VALUE ...` changes attributes before validation, so an "
         "overridden value is checked exactly like one written in the file; an error on it "
         "says `(from --set KEY=VALUE)` and names the line of the element it lands on. "
         "`KEY` is a dot path of elements ending in an attribute:\n\n"
      << "- `ELEMENT.ATTRIBUTE` for an element directly inside `<kelp>`, e.g. "
         "`solver.rtol=1e-9`, `run.end_time=2`; the root's own attributes are "
         "`kelp.ATTRIBUTE`, e.g. `kelp.name=sweep_1`. A leading `kelp.` is also accepted "
         "before any other key.\n"
      << "- Nested elements chain with dots: `stem.line_load.q=0.004`, "
         "`stem.tip_load.force=0 0 -1e-3`; a canopy's template stem: "
         "`canopy[NAME].stem.segments=20`, `canopy[NAME].stem.line_load.q=0.004`.\n"
      << "- An element that may appear more than once (`<stem>`, `<canopy>`; in `<fluid>`: "
         "`<fluid_box>`, "
         "`<tank>`, `<boundary_box>`, `<boundary_cylinder>`, `<gauge>`) is selected by its "
         "name: `stem[NAME].segments=40`, `fluid.gauge[p1].interval=0.01`. Without `[NAME]` the "
         "key is allowed only when the case has exactly one such element, e.g. "
         "`fluid.fluid_box.hi=0.4 0 0.3`.\n"
      << "- A missing at-most-once element on the path (e.g. `<line_load>`, `<solver>`) is "
         "created, so a sweep can add a load; its required attributes must then be set too.\n"
      << "- Later `--set`s win over earlier ones. Unknown elements or attributes in a key, a "
         "`[NAME]` that matches no element, and a `KEY=VALUE` without `=` or with an empty "
         "key are errors.\n\n"
      << "All keys:\n\n| Key | Allowed |\n|---|---|\n";
  for (const ElementDef& e : schema()) {
    for (const AttrDef& a : e.attrs) {
      std::string key = code(key_prefix(e, false) + "." + a.name);
      if (has_multi_ancestor(e))
        key += ", " + code(key_prefix(e, true) + "." + a.name);
      out << "| " << key << " | " << allowed_text(a) << " |\n";
    }
  }
  out << "\n";

  out << "## Error messages\n\n"
      << "Every problem stops the parse with one message of the form\n\n"
      << "```\nFILE:LINE: <ELEMENT name=\"NAME\">: WHAT; allowed: WHAT IS ALLOWED\n```\n\n"
      << "for example\n\n```\n"
      << "cases/bad.xml:12: <stem name=\"s1\">: attribute 'segments' = '0' is out of range; "
         "allowed: integer in [1, 10000]\n"
      << "cases/bad.xml:7: <stem name=\"s1\">: unknown attribute 'segmnets'; did you mean "
         "'segments'? (allowed: name, length, ...)\n"
      << "cases/bad.xml:3: <kelp name=\"c\">: unknown element <stme>; did you mean <stem>? "
         "(allowed in <kelp>: gravity, buoyancy, solver, run, stem); note: ...\n"
      << "cases/bad.xml:9: <stem name=\"s1\">: missing required attribute 'length' [m]; "
         "allowed: real > 0 [m]\n"
      << "cases/bad.xml: --set stem.segmnts=4: unknown attribute 'segmnts' of <stem>; did you "
         "mean 'segments'? (allowed: ...)\n"
      << "cases/bad.xml:4: <stem name=\"s1\">: attribute 'segments' = '0' (from --set "
         "stem.segments=0) is out of range; allowed: integer in [1, 10000]\n"
      << "```\n\n"
      << "Nested elements are shown with their parent, e.g. `<line_load> in <stem "
         "name=\"s1\">`. XML syntax errors are reported as `FILE: XML syntax error at line N: "
         "...` with what is wrong (e.g. an attribute given twice, with both lines) and the XML "
         "parser's error name. A case file is UTF-8 (or ASCII) text, a regular file of at most "
      << (kMaxCaseFileBytes >> 20)
      << " MiB, without NUL bytes or references to the NUL character (`&#0;`). Names and "
         "values quoted in a message are cut to their first "
      << kMaxQuotedChars << " characters.\n";
  return out.str();
}

}  // namespace kelp::casefile
