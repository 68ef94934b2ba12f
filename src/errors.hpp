#pragma once
/// @file
/// The two kinds of failure the ehctl tool reports, and the exit status each maps to
/// (docs/interfaces.md): bad usage or bad input → 2, a failure while running → 1.
///
/// Throw `InputError` when the user can fix the problem by changing the command line
/// or an input file; its message names the file, line and column or the field. Throw
/// `RunError` when valid input could not be processed (a fit that does not converge,
/// an output file that cannot be written). main() prints "error: <what>" and exits.

#include <stdexcept>
#include <string>

namespace ehctl::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailure = 1;
inline constexpr int kExitBadInput = 2;

/// Bad usage or bad input: exit status 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// Failure while running on valid input: exit status 1.
class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace ehctl::cli
