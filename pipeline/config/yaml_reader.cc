#include "pipeline/config/yaml_reader.h"

#include <cmath>
#include <map>

#include "core/text_format.h"

namespace fleetmap::pipeline {
namespace {

std::string Describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

}  // namespace

void YamlContext::Add(const YAML::Node& at, const std::string& key,
                      const std::string& message) {
  int line = 0;
  if (at.IsDefined() && at.Mark().line >= 0) line = at.Mark().line + 1;
  diagnostics.push_back({file, line, key, message});
}

void YamlContext::ThrowIfAny() const {
  if (!diagnostics.empty()) throw ConfigError(diagnostics);
}

YamlMap::YamlMap(const YAML::Node& node, std::string path,
                 YamlContext* context)
    : node_(node), path_(std::move(path)), context_(context) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    context_->Add(node_, path_.empty() ? "(top level)" : path_,
                  "expected a mapping of keys, got " + Describe(node_));
    valid_ = false;
    return;
  }
  // YAML forbids a key twice in one mapping, but yaml-cpp keeps both and
  // looks up the first: say so rather than silently ignore one of them.
  if (!node_.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) continue;
    const std::string key = kv.first.Scalar();
    const int line = kv.first.Mark().line + 1;
    const auto [it, fresh] = first_line.emplace(key, line);
    if (!fresh) {
      context_->Add(kv.first, PathOf(key),
                    "duplicate key (first given on line " + std::to_string(it->second) + ")");
    }
  }
}

bool YamlMap::Has(const std::string& key) const {
  return valid_ && node_.IsMap() && node_[key].IsDefined() &&
         !node_[key].IsNull();
}

std::string YamlMap::PathOf(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

YAML::Node YamlMap::Lookup(const std::string& key) {
  known_.insert(key);
  if (!Has(key)) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

YAML::Node YamlMap::LookupValue(const std::string& key) {
  if (valid_ && node_.IsMap() && node_[key].IsDefined() && node_[key].IsNull()) {
    known_.insert(key);
    context_->Add(node_[key], PathOf(key),
                  "the key is given without a value ('~', 'null' or nothing); give a value, or "
                  "remove the key for the default");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return Lookup(key);
}

void ApplyMergeKeys(YAML::Node node) {
  // An explicit stack, not recursion: a hostile file may nest deeply.
  std::vector<YAML::Node> todo{node};
  // Aliases share nodes, so a hostile file can make the tree exponential:
  // the walk stops after a bounded number of nodes.
  long visits = 0;
  while (!todo.empty() && ++visits < 1000000) {
    YAML::Node n = todo.back();
    todo.pop_back();
    if (n.IsSequence()) {
      for (YAML::Node child : n) todo.push_back(child);
      continue;
    }
    if (!n.IsMap()) continue;
    if (n["<<"].IsDefined()) {
      YAML::Node merge = n["<<"];
      std::vector<YAML::Node> sources;
      if (merge.IsMap()) sources.push_back(merge);
      if (merge.IsSequence()) {
        for (YAML::Node m : merge) {
          if (m.IsMap()) sources.push_back(m);
        }
      }
      if (!sources.empty()) {
        n.remove("<<");
        for (const YAML::Node& src : sources) {
          for (const auto& kv : src) {
            if (kv.first.IsScalar() && !n[kv.first.Scalar()].IsDefined()) {
              n[kv.first.Scalar()] = kv.second;
            }
          }
        }
      }
    }
    for (const auto& kv : n) todo.push_back(kv.second);
  }
}

std::optional<double> YamlMap::NumberOf(const YAML::Node& n,
                                        const std::string& path, Range range,
                                        YamlContext* context) {
  if (!n.IsScalar()) {
    context->Add(n, path, "expected a number, got " + Describe(n));
    return std::nullopt;
  }
  double v = 0.0;
  const std::string& text = n.Scalar();
  // yaml-cpp reads ".nan"/".inf"; plain "nan"/"inf" go through strtod.
  char* end = nullptr;
  v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      context->Add(n, path, "expected a number, got " + Describe(n));
      return std::nullopt;
    }
  }
  if (!std::isfinite(v)) {
    context->Add(n, path, "expected a finite number, got " + Describe(n));
    return std::nullopt;
  }
  if (!range.Contains(v)) {
    context->Add(n, path,
                 "expected a number " + range.ToString() + ", got " + text);
    return std::nullopt;
  }
  return v;
}

std::optional<double> YamlMap::OptionalNumber(const std::string& key,
                                              Range range) {
  YAML::Node n = LookupValue(key);
  if (!n.IsDefined()) return std::nullopt;
  return NumberOf(n, PathOf(key), range, context_);
}

double YamlMap::Number(const std::string& key, double fallback, Range range) {
  return OptionalNumber(key, range).value_or(fallback);
}

double YamlMap::RequiredNumber(const std::string& key, Range range) {
  if (!Has(key)) {
    known_.insert(key);
    context_->Add(node_, PathOf(key),
                  "required key is missing (a number " + range.ToString() + ")");
    return range.min > -1e299 ? range.min : 0.0;
  }
  return Number(key, 0.0, range);
}

long YamlMap::Integer(const std::string& key, long fallback, Range range) {
  YAML::Node n = LookupValue(key);
  if (!n.IsDefined()) return fallback;
  auto v = NumberOf(n, PathOf(key), range, context_);
  if (!v) return fallback;
  if (std::floor(*v) != *v) {
    context_->Add(n, PathOf(key), "expected a whole number, got " + n.Scalar());
    return fallback;
  }
  return static_cast<long>(*v);
}

bool YamlMap::Bool(const std::string& key, bool fallback) {
  YAML::Node n = LookupValue(key);
  if (!n.IsDefined()) return fallback;
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  context_->Add(n, PathOf(key), "expected true or false, got " + Describe(n));
  return fallback;
}

std::string YamlMap::String(const std::string& key,
                            const std::string& fallback) {
  YAML::Node n = LookupValue(key);
  if (!n.IsDefined()) return fallback;
  if (!n.IsScalar()) {
    context_->Add(n, PathOf(key), "expected text, got " + Describe(n));
    return fallback;
  }
  return n.Scalar();
}

std::string YamlMap::RequiredString(const std::string& key) {
  if (!Has(key)) {
    known_.insert(key);
    context_->Add(node_, PathOf(key), "required key is missing (text)");
    return "";
  }
  return String(key, "");
}

std::string YamlMap::Choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& choices) {
  YAML::Node n = Lookup(key);
  const std::string v = String(key, fallback);
  for (const std::string& c : choices) {
    if (c == v) return v;
  }
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  std::string hint = DidYouMean(v, choices);
  context_->Add(n, PathOf(key),
                "expected one of " + list + ", got '" + Printable(v) + "'" +
                    (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  return fallback;
}

std::vector<std::string> YamlMap::Keys() const {
  std::vector<std::string> keys;
  if (!valid_ || !node_.IsMap()) return keys;
  for (auto it = node_.begin(); it != node_.end(); ++it) keys.push_back(it->first.Scalar());
  return keys;
}

YamlMap YamlMap::Map(const std::string& key) {
  return YamlMap(Lookup(key), PathOf(key), context_);
}

YAML::Node YamlMap::Raw(const std::string& key) { return Lookup(key); }

std::optional<double> YamlMap::NumberOrAuto(const std::string& key, Range range) {
  const YAML::Node n = LookupValue(key);
  if (!n.IsDefined() || (n.IsScalar() && n.Scalar() == "auto")) return std::nullopt;
  if (n.IsScalar()) {
    char* end = nullptr;
    const std::string& text = n.Scalar();
    std::strtod(text.c_str(), &end);
    bool numeric = !text.empty() && end == text.c_str() + text.size();
    if (!numeric) {
      try {
        (void)n.as<double>();  // YAML's own forms: .nan, .inf
        numeric = true;
      } catch (const YAML::Exception&) {
      }
    }
    if (numeric) return NumberOf(n, PathOf(key), range, context_);
  }
  context_->Add(n, PathOf(key),
                "expected a number " + range.ToString() + " or auto, got " + Describe(n));
  return std::nullopt;
}

bool YamlMap::IsAuto(const std::string& key) const {
  return Has(key) && node_[key].IsScalar() && node_[key].Scalar() == "auto";
}

void YamlMap::Finish() {
  if (!valid_ || !node_.IsMap()) return;
  std::vector<std::string> known(known_.begin(), known_.end());
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (known_.count(key)) continue;
    // x-anything holds YAML anchors for merge keys, as in Compose files.
    if (key.rfind("x-", 0) == 0) continue;
    const std::string hint = DidYouMean(key, known);
    context_->Add(it->first, PathOf(key),
                  "unknown key" +
                      (hint.empty() ? std::string(" (not used by fleetmap)")
                                    : " (did you mean '" + hint + "'?)"));
  }
}

}  // namespace fleetmap::pipeline
