#pragma once
#include <functional>
#include <map>
#include <string>

#include "core/option_schema.h"
#include "pipeline/config/yaml_reader.h"

namespace fleetmap::pipeline {

/// Reads field `f` of `*o` from mapping `m` as its kind says, with YamlMap's
/// typed reads: a bad value is a diagnostic naming file, line and key, and
/// leaves the value as it was, as does a key not given.
template <class O>
void ReadOptionField(YamlMap& m, const std::string& key, const OptionField<O>& f, O* o) {
  const OptionValue now = f.get(*o);
  switch (f.kind) {
    case OptionKind::kBool:
      f.set(*o, m.Bool(key, std::get<bool>(now)));
      return;
    case OptionKind::kChoice:
      f.set(*o, m.Choice(key, std::get<std::string>(now), f.names));
      return;
    case OptionKind::kInteger:
      f.set(*o, static_cast<double>(m.Integer(
                    key, static_cast<long>(std::get<double>(now)), f.range)));
      return;
    case OptionKind::kNumber:
      if (!f.auto_allowed) {
        f.set(*o, m.Number(key, std::get<double>(now), f.range));
      } else if (const std::optional<double> v = m.NumberOrAuto(key, f.range)) {
        f.set(*o, *v);
      } else if (m.IsAuto(key)) {
        f.set(*o, OptionValue());
      }
      return;
  }
}

/// Reads every option of `schema` from the section mapping `m` into `*o`:
/// the plain keys, then `between` (keys the schema does not hold, such as
/// simulation.abort_at_s), then each nested mapping (wind.speed_mps from
/// `wind:`), each finished (its unknown keys reported) before the next, and
/// `m` last.
template <class O>
void ReadOptions(YamlMap& m, const OptionSchema<O>& schema, O* o,
                 const std::function<void()>& between = {}) {
  for (const OptionField<O>& f : schema.fields()) {
    if (f.key.find('.') == std::string::npos) ReadOptionField(m, f.key, f, o);
  }
  if (between) between();
  std::string open_prefix;
  std::map<std::string, YamlMap> nested;
  for (const OptionField<O>& f : schema.fields()) {
    const size_t dot = f.key.find('.');
    if (dot == std::string::npos) continue;
    const std::string prefix = f.key.substr(0, dot);
    if (prefix != open_prefix) {
      if (!open_prefix.empty()) nested.at(open_prefix).Finish();
      nested.emplace(prefix, m.Map(prefix));
      open_prefix = prefix;
    }
    ReadOptionField(nested.at(prefix), f.key.substr(dot + 1), f, o);
  }
  if (!open_prefix.empty()) nested.at(open_prefix).Finish();
  m.Finish();
}

}  // namespace fleetmap::pipeline
