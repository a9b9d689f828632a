#include "core/option_schema.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace fleetmap {
namespace {

// A whole number as it is (a bound of 5e7 reads 50000000), others to 10
// digits.
std::string FormatNumber(double v) {
  if (std::floor(v) == v && std::fabs(v) < 1e16) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

bool Range::Contains(double v) const {
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::ToString() const {
  const bool has_min = min > -1e299, has_max = max < 1e299;
  if (has_min && has_max) {
    return std::string(min_open ? "(" : "[") + FormatNumber(min) + ", " + FormatNumber(max) +
           (max_open ? ")" : "]");
  }
  if (has_min) return std::string(min_open ? "> " : ">= ") + FormatNumber(min);
  if (has_max) return std::string(max_open ? "< " : "<= ") + FormatNumber(max);
  return "any finite number";
}

namespace {

// An option's kind, range and names in words: as the docs' type column
// (`markdown`: "number in [0, 1)", "`a`, `b` or `c`") or as a message says
// what was expected ("a number in [0, 1)", "one of a, b, c").
std::string DescribeOption(OptionKind kind, const Range& range,
                           const std::vector<std::string>& names, bool auto_allowed,
                           bool markdown) {
  std::string t;
  switch (kind) {
    case OptionKind::kBool:
      t = markdown ? "bool" : "true or false";
      break;
    case OptionKind::kChoice:
      t = markdown ? "" : "one of ";
      for (size_t i = 0; i < names.size(); ++i) {
        const bool last = i + 1 == names.size();
        t += (i == 0 ? "" : markdown && last ? " or " : ", ") +
             (markdown ? "`" + names[i] + "`" : names[i]);
      }
      break;
    case OptionKind::kNumber:
    case OptionKind::kInteger: {
      const bool whole = kind == OptionKind::kInteger;
      t = markdown ? (whole ? "integer" : "number") : (whole ? "a whole number" : "a number");
      const std::string r = range.ToString();
      if (r != "any finite number") t += (r[0] == '[' || r[0] == '(' ? " in " : " ") + r;
      break;
    }
  }
  if (!auto_allowed) return t;
  return t + (markdown ? " or `auto`" : " or auto");
}

}  // namespace

std::string OptionTypeText(OptionKind kind, const Range& range,
                           const std::vector<std::string>& names, bool auto_allowed) {
  return DescribeOption(kind, range, names, auto_allowed, true);
}

std::string OptionExpectedText(OptionKind kind, const Range& range,
                               const std::vector<std::string>& names, bool auto_allowed) {
  return DescribeOption(kind, range, names, auto_allowed, false);
}

std::optional<OptionValue> ParseOptionValue(OptionKind kind, bool auto_allowed,
                                            const std::string& text) {
  if (auto_allowed && text == "auto") return OptionValue();
  switch (kind) {
    case OptionKind::kBool:
      if (text == "true") return OptionValue(true);
      if (text == "false") return OptionValue(false);
      return std::nullopt;
    case OptionKind::kChoice:
      return OptionValue(text);
    case OptionKind::kNumber:
    case OptionKind::kInteger: {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
        return std::nullopt;
      }
      return OptionValue(v);
    }
  }
  return std::nullopt;
}

std::string OptionValueText(const OptionValue& value) {
  if (std::holds_alternative<std::monostate>(value)) return "auto";
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const std::string* s = std::get_if<std::string>(&value)) return *s;
  std::ostringstream s;
  s.precision(12);
  s << std::get<double>(value);
  return s.str();
}

std::string OptionValueProblem(const std::string& key, OptionKind kind, const Range& range,
                               const std::vector<std::string>& names, bool auto_allowed,
                               const OptionValue& value) {
  const std::string expected =
      key + " must be " + OptionExpectedText(kind, range, names, auto_allowed) + ", got ";
  if (std::holds_alternative<std::monostate>(value)) {
    return auto_allowed ? "" : expected + "auto";
  }
  switch (kind) {
    case OptionKind::kBool:
      return std::holds_alternative<bool>(value) ? "" : expected + OptionValueText(value);
    case OptionKind::kChoice:
      if (const std::string* s = std::get_if<std::string>(&value)) {
        for (const std::string& n : names) {
          if (n == *s) return "";
        }
      }
      return expected + OptionValueText(value);
    case OptionKind::kNumber:
    case OptionKind::kInteger: {
      const double* v = std::get_if<double>(&value);
      if (v && std::isfinite(*v) && range.Contains(*v) &&
          (kind == OptionKind::kNumber || std::floor(*v) == *v)) {
        return "";
      }
      return expected + OptionValueText(value);
    }
  }
  return "";
}

}  // namespace fleetmap
