#pragma once
#include <CLI/CLI.hpp>

#include <string>

#include "core/option_schema.h"

namespace fleetmap::pipeline {

/// Adds the flag of option `key` of `schema` to command `c` (`--gsd-m` for
/// `gsd_m`), writing into `*o`: its check is the schema's range or names,
/// its help `help_prefix` and the option's meaning, its default `*o`'s.
template <class O>
CLI::Option* AddOptionFlag(CLI::App* c, const OptionSchema<O>& schema, const std::string& key,
                           O* o, const std::string& help_prefix) {
  const OptionField<O>* f = schema.Find(key);
  if (f == nullptr) throw std::logic_error("no option " + key + " in the schema");
  std::string flag = "--" + key;
  for (char& ch : flag) ch = ch == '_' ? '-' : ch;
  std::string help = help_prefix + f->doc;
  std::erase(help, '`');
  const OptionKind kind = f->kind;
  const bool auto_allowed = f->auto_allowed;
  CLI::Option* option = c->add_option_function<std::string>(
      flag,
      [f, o, kind, auto_allowed](const std::string& text) {
        f->set(*o, *ParseOptionValue(kind, auto_allowed, text));
      },
      help);
  const std::string type = OptionExpectedText(kind, f->range, f->names, auto_allowed);
  option->type_name(kind == OptionKind::kChoice ? "TEXT" : kind == OptionKind::kBool ? "BOOL"
                                                                                       : "NUMBER");
  option->check(CLI::Validator(
      [f, kind, auto_allowed](std::string& text) -> std::string {
        const std::optional<OptionValue> v = ParseOptionValue(kind, auto_allowed, text);
        if (!v) {
          return f->key + " must be " +
                 OptionExpectedText(kind, f->range, f->names, auto_allowed) + ", got " + text;
        }
        return OptionSchema<O>::ProblemOf(*f, *v);
      },
      type));
  option->default_str(OptionValueText(f->get(*o)));
  return option;
}

}  // namespace fleetmap::pipeline
