#pragma once
#include <string>
#include <vector>

#include "core/error.h"

namespace fleetmap::pipeline {

/// One problem found in a configuration file.
struct Diagnostic {
  std::string file;
  int line = 0;         ///< 1-based; 0 when unknown
  std::string key;      ///< dotted key path, "fleet[1].altitude_m"
  std::string message;  ///< what is wrong and what was expected

  /// "mission.yaml:12: fleet[1].altitude_m: expected ..., got -5".
  std::string ToString() const;
};

/// A configuration that cannot be used; what() lists every diagnostic, one
/// per line. Exit code 2.
class ConfigError : public Error {
 public:
  explicit ConfigError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// The closest candidate within a small edit distance, or "".
std::string DidYouMean(const std::string& word,
                       const std::vector<std::string>& candidates);

}  // namespace fleetmap::pipeline
