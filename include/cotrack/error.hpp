#pragma once
// The one exception family of cotrack's library code for bad user input.
//
// Every error a user can cause (a scenario file, a --set override, an output folder)
// is reported as an InputError that names where it happened: the file, the line
// (1-based, 0 when the source has no lines, such as a command-line override), the
// dotted key (e.g. "controller.period", "robots[2].pose") and what was expected.
// The command line prints `what()` on one line and exits with status 2.

#include <stdexcept>
#include <string>

namespace cotrack {

struct SourceLocation {
  std::string file;  ///< file name as the user gave it, "<embedded paper scenario>", "--set"
  int line = 0;      ///< 1-based line, 0 if unknown / not applicable
  std::string key;   ///< dotted key path, empty for the whole document
};

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, std::string message);

  const SourceLocation& where() const noexcept { return where_; }
  /// The message without the location prefix.
  const std::string& message() const noexcept { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

/// "file:line: key: message" (parts that are empty are left out).
std::string format_location(const SourceLocation& where);

}  // namespace cotrack
