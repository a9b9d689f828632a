#pragma once
// One table per options struct: each option's key, type, range or names,
// default (the struct's own) and meaning. The mission file's loader, the
// command line's flags, each module's IsValid and the docs' option tables
// are all made from it, so that a range is written once.
#include <functional>

#include "core/error.h"
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace fleetmap {

/// An allowed range for a number; bounds are inclusive unless marked open.
struct Range {
  double min = -1e300;
  double max = 1e300;
  bool min_open = false;
  bool max_open = false;

  static Range Positive() { return {0, 1e300, true, false}; }
  static Range NonNegative() { return {0, 1e300, false, false}; }
  static Range Fraction() { return {0, 1, false, true}; }  ///< [0, 1)
  bool Contains(double v) const;
  /// "[0, 1)", "> 0", ">= 400", "any finite number".
  std::string ToString() const;
};

/// The kinds of value an option takes.
enum class OptionKind {
  kNumber,   ///< a finite number in `range`
  kInteger,  ///< a whole number in `range`
  kBool,     ///< true or false
  kChoice,   ///< one of `names`
};

/// An option's value, whatever its kind: a number (also an integer), a
/// bool, a choice's name; std::monostate for `auto`.
using OptionValue = std::variant<std::monostate, double, bool, std::string>;

/// One row of an options struct's table.
template <class O>
struct OptionField {
  /// The mission file's key inside the struct's section; a dotted key
  /// ("wind.speed_mps") is in a mapping of its own. The command line's
  /// flag is the key with '-' for '_' (--gsd-m).
  std::string key;
  OptionKind kind = OptionKind::kNumber;
  Range range;                     ///< kNumber, kInteger
  std::vector<std::string> names;  ///< kChoice
  bool auto_allowed = false;       ///< the word `auto` is a value (std::monostate)
  std::string doc;                 ///< the docs' meaning, one sentence or more
  std::function<OptionValue(const O&)> get;
  std::function<void(O&, const OptionValue&)> set;
};

/// The table of options struct `O`, built field by field.
template <class O>
class OptionSchema {
 public:
  /// A number member (double) in `range`.
  OptionSchema& Number(std::string key, double O::*m, Range range, std::string doc) {
    return Add(std::move(key), OptionKind::kNumber, range, {}, false, std::move(doc),
               [m](const O& o) { return OptionValue(o.*m); },
               [m](O& o, const OptionValue& v) { o.*m = std::get<double>(v); });
  }
  /// A number in `range` or `auto` (std::nullopt).
  OptionSchema& NumberOrAuto(std::string key, std::optional<double> O::*m, Range range,
                             std::string doc) {
    return Add(std::move(key), OptionKind::kNumber, range, {}, true, std::move(doc),
               [m](const O& o) { return o.*m ? OptionValue(*(o.*m)) : OptionValue(); },
               [m](O& o, const OptionValue& v) {
                 o.*m = std::holds_alternative<double>(v)
                            ? std::optional<double>(std::get<double>(v))
                            : std::nullopt;
               });
  }
  /// A whole-number member (int or long) in `range`.
  template <class I>
  OptionSchema& Integer(std::string key, I O::*m, Range range, std::string doc) {
    return Add(std::move(key), OptionKind::kInteger, range, {}, false, std::move(doc),
               [m](const O& o) { return OptionValue(static_cast<double>(o.*m)); },
               [m](O& o, const OptionValue& v) { o.*m = static_cast<I>(std::get<double>(v)); });
  }
  OptionSchema& Bool(std::string key, bool O::*m, std::string doc) {
    return Add(std::move(key), OptionKind::kBool, {}, {}, false, std::move(doc),
               [m](const O& o) { return OptionValue(o.*m); },
               [m](O& o, const OptionValue& v) { o.*m = std::get<bool>(v); });
  }
  /// An enum member whose values are 0, 1, ... in the order of `names`.
  template <class E>
  OptionSchema& Choice(std::string key, E O::*m, std::vector<std::string> names,
                       std::string doc) {
    const std::vector<std::string> list = names;
    return Add(std::move(key), OptionKind::kChoice, {}, std::move(names), false, std::move(doc),
               [m, list](const O& o) {
                 return OptionValue(list.at(static_cast<size_t>(o.*m)));
               },
               [m, list](O& o, const OptionValue& v) {
                 for (size_t i = 0; i < list.size(); ++i) {
                   if (list[i] == std::get<std::string>(v)) o.*m = static_cast<E>(i);
                 }
               });
  }
  /// A text member that holds one of `names`.
  OptionSchema& Choice(std::string key, std::string O::*m, std::vector<std::string> names,
                       std::string doc) {
    return Add(std::move(key), OptionKind::kChoice, {}, std::move(names), false, std::move(doc),
               [m](const O& o) { return OptionValue(o.*m); },
               [m](O& o, const OptionValue& v) { o.*m = std::get<std::string>(v); });
  }
  /// A member of a nested struct (`O::*outer`'s `Inner::*inner`), its key
  /// dotted: Nested("wind", &O::wind, sub) adds sub's fields as wind.<key>.
  template <class Inner>
  OptionSchema& Nested(const std::string& prefix, Inner O::*outer,
                       const OptionSchema<Inner>& sub) {
    for (const OptionField<Inner>& f : sub.fields()) {
      OptionField<O> g;
      g.key = prefix + "." + f.key;
      g.kind = f.kind;
      g.range = f.range;
      g.names = f.names;
      g.auto_allowed = f.auto_allowed;
      g.doc = f.doc;
      g.get = [outer, get = f.get](const O& o) { return get(o.*outer); };
      g.set = [outer, set = f.set](O& o, const OptionValue& v) { set(o.*outer, v); };
      fields_.push_back(std::move(g));
    }
    return *this;
  }

  const std::vector<OptionField<O>>& fields() const { return fields_; }
  /// The field with `key`; nullptr when there is none.
  const OptionField<O>* Find(const std::string& key) const {
    for (const OptionField<O>& f : fields_) {
      if (f.key == key) return &f;
    }
    return nullptr;
  }

  /// Whether every option of `o` is in its range or among its names; the
  /// first one that is not in `*why` ("gsd_m = -1 is not [0, 10]").
  bool Check(const O& o, std::string* why) const {
    for (const OptionField<O>& f : fields_) {
      const std::string problem = ProblemOf(f, f.get(o));
      if (problem.empty()) continue;
      if (why) *why = problem;
      return false;
    }
    return true;
  }

  /// Why `value` does not fit field `f` ("" when it does).
  static std::string ProblemOf(const OptionField<O>& f, const OptionValue& value);

 private:
  OptionSchema& Add(std::string key, OptionKind kind, Range range, std::vector<std::string> names,
                    bool auto_allowed, std::string doc,
                    std::function<OptionValue(const O&)> get,
                    std::function<void(O&, const OptionValue&)> set) {
    fields_.push_back({std::move(key), kind, range, std::move(names), auto_allowed,
                       std::move(doc), std::move(get), std::move(set)});
    return *this;
  }

  std::vector<OptionField<O>> fields_;
};

/// Why `value` is not a value of an option of this kind, range, names and
/// `auto` ("" when it is), naming `key`.
std::string OptionValueProblem(const std::string& key, OptionKind kind, const Range& range,
                               const std::vector<std::string>& names, bool auto_allowed,
                               const OptionValue& value);

/// What an option of this kind takes, for messages: "a number in [0, 1)",
/// "a whole number >= 1", "one of orb, sift, akaze", "true or false", each
/// with "or auto" where that is allowed.
std::string OptionExpectedText(OptionKind kind, const Range& range,
                               const std::vector<std::string>& names, bool auto_allowed);

/// `text` (a command-line value) as a value of an option of `kind`: a
/// number, `auto` where allowed, true or false, a name; nullopt when it is
/// not one (a name is checked against the names by OptionValueProblem).
std::optional<OptionValue> ParseOptionValue(OptionKind kind, bool auto_allowed,
                                            const std::string& text);

/// `value` as the docs and messages print it: 0.6, true, ZSTD, auto.
std::string OptionValueText(const OptionValue& value);

/// The docs' type column for an option: "number in [0, 1)", "integer >= 1",
/// "`orb`, `sift` or `akaze`", "number in [0, 10] or `auto`", "bool".
std::string OptionTypeText(OptionKind kind, const Range& range,
                           const std::vector<std::string>& names, bool auto_allowed);

template <class O>
std::string OptionSchema<O>::ProblemOf(const OptionField<O>& f, const OptionValue& value) {
  return OptionValueProblem(f.key, f.kind, f.range, f.names, f.auto_allowed, value);
}

/// Throws fleetmap::Error (exit 2) from `source` unless `options.IsValid`:
/// each module checks its options where it is entered, whoever calls it.
template <class O>
void RequireValid(const O& options, ErrorSource source);

/// The docs' table of a schema: | key | type | default | meaning |, each
/// key as `prefix` + key, the defaults those of `O{}`.
template <class O>
std::string OptionTable(const OptionSchema<O>& schema, const std::string& prefix = "") {
  const O defaults{};
  std::string t = "| key | type | default | meaning |\n| --- | --- | --- | --- |\n";
  for (const OptionField<O>& f : schema.fields()) {
    t += "| `" + prefix + f.key + "` | " +
         OptionTypeText(f.kind, f.range, f.names, f.auto_allowed) + " | " +
         OptionValueText(f.get(defaults)) + " | " + f.doc + " |\n";
  }
  return t;
}

template <class O>
void RequireValid(const O& options, ErrorSource source) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(source, "invalid options: " + why);
}

}  // namespace fleetmap
