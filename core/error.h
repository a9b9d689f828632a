#pragma once
#include <stdexcept>
#include <string>

namespace fleetmap {

/// The one exception fleetmap throws for bad input or failed I/O. The message
/// names the module and the offending value; `exit_code` is what the CLI
/// returns (2 = bad input/config, 3 = I/O failure, 4 = a stage failed).
class Error : public std::runtime_error {
 public:
  Error(const std::string& module, const std::string& message,
        int exit_code = 2)
      : std::runtime_error(module + ": " + message),
        module_(module),
        message_(message),
        exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }
  const std::string& module() const { return module_; }
  /// The message without the module.
  const std::string& message() const { return message_; }

 private:
  std::string module_;
  std::string message_;
  int exit_code_;
};

}  // namespace fleetmap
