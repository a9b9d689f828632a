#pragma once
#include <filesystem>
#include <string>

namespace fleetmap {

/// The rule for a name that becomes part of a file name (a vehicle id: its
/// `<id>.plan`, `<id>.csv` and `<id>_nnn.jpg`): 1 to 32 of A-Z, a-z, 0-9,
/// `_` and `-`, and none of the names fleetmap gives its own files
/// (`metrics`, `cameras`, ...) or that Windows reserves (`con`, `nul`, ...),
/// in any case.
inline constexpr const char* kSafeNameRule = "1 to 32 of the characters A-Z a-z 0-9 _ -";

/// Why `name` breaks the rule ("" when it keeps it), e.g. "holds '/'".
std::string SafeNameProblem(const std::string& name);

/// `name` in lower case: two names that fold to the same text would name the
/// same file on a case-insensitive disk.
std::string FoldCase(const std::string& name);

/// `dir`/`name`, for every file fleetmap writes under OUT whose name comes
/// from the input: `name` must be one plain file name (not empty, not `.` or
/// `..`, no `/`, no NUL), else fleetmap::Error (exit 3). The names reaching
/// it were checked at validation, so this only stops a bug from writing
/// outside OUT.
std::filesystem::path OutputPath(const std::filesystem::path& dir, const std::string& name);

}  // namespace fleetmap
