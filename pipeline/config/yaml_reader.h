#pragma once
#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/option_schema.h"
#include "pipeline/config/diagnostics.h"

namespace fleetmap::pipeline {

/// Collects the diagnostics of one file while it is read.
struct YamlContext {
  std::string file;
  std::vector<Diagnostic> diagnostics;

  void Add(const YAML::Node& at, const std::string& key,
           const std::string& message);
  /// Throws ConfigError when anything was added.
  void ThrowIfAny() const;
};

/// Applies YAML merge keys (`<<: *anchor`, or a list of anchors) in place,
/// everywhere below `node`: the merged map's keys are added where the map
/// does not give them itself, and the `<<` key is removed. yaml-cpp 0.7
/// parses `<<` as a plain key.
void ApplyMergeKeys(YAML::Node node);

/// Reads one YAML mapping with typed, range-checked accessors. Every key an
/// accessor asks for becomes known; Finish() reports the keys nobody asked
/// for, with a did-you-mean. Bad values become diagnostics and the default is
/// returned, so one pass reports every problem in the file.
class YamlMap {
 public:
  YamlMap(const YAML::Node& node, std::string path, YamlContext* context);

  bool Has(const std::string& key) const;
  bool valid() const { return valid_; }
  const YAML::Node& node() const { return node_; }
  /// Dotted path of a key inside this map.
  std::string PathOf(const std::string& key) const;

  double Number(const std::string& key, double fallback, Range range = {});
  double RequiredNumber(const std::string& key, Range range = {});
  std::optional<double> OptionalNumber(const std::string& key, Range range = {});
  /// A number in `range` or the word `auto`: nullopt when the key is absent,
  /// `auto`, or bad (a diagnostic then says both are allowed).
  std::optional<double> NumberOrAuto(const std::string& key, Range range = {});
  /// Whether the key holds the word `auto`.
  bool IsAuto(const std::string& key) const;
  long Integer(const std::string& key, long fallback, Range range = {});
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  std::string RequiredString(const std::string& key);
  /// One of `choices`; a diagnostic lists them otherwise.
  std::string Choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices);
  /// The mapping's keys, in the file's order (none when it is no mapping).
  std::vector<std::string> Keys() const;
  /// A child mapping (an empty, valid one when the key is absent).
  YamlMap Map(const std::string& key);
  /// The raw child node, marking the key as known (undefined when absent).
  YAML::Node Raw(const std::string& key);
  /// Reports unknown keys. Call once all accessors have run.
  void Finish();

  /// Reads a number from any node (for sequence items).
  static std::optional<double> NumberOf(const YAML::Node& n,
                                        const std::string& path, Range range,
                                        YamlContext* context);

 private:
  YAML::Node Lookup(const std::string& key);
  /// Lookup for a key that must hold a value: a key given with nothing
  /// (`key: ~`, `key:`) is a diagnostic, not the default.
  YAML::Node LookupValue(const std::string& key);

  YAML::Node node_;
  std::string path_;
  YamlContext* context_;
  std::set<std::string> known_;
  bool valid_ = true;
};

}  // namespace fleetmap::pipeline
