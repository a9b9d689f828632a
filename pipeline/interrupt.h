#pragma once
#include <string>

namespace fleetmap::pipeline {

/// Exit codes of a run stopped by a signal, as shells report them (128 + the
/// signal's number).
inline constexpr int kExitInterrupted = 130;  ///< SIGINT (Ctrl-C)
inline constexpr int kExitTerminated = 143;   ///< SIGTERM

/// Makes SIGINT and SIGTERM end the process at once with one line on
/// stderr, "interrupted at STAGE", and the exit code above. What the run
/// completed stays (each stage's folder is committed whole, with its result
/// recorded), what it was writing is a hidden .partial folder that the next
/// run removes, and the kernel releases OUT's lock. For main() only: tests
/// run the CLI in their own process.
void InstallInterruptHandlers();

/// The stage running now and the command that resumes the run there, for
/// the interrupt's message. Called from one thread.
void SetInterruptStage(const std::string& stage, const std::string& resume);

}  // namespace fleetmap::pipeline
