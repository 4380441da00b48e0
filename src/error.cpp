#include "cotrack/error.hpp"

#include <utility>

namespace cotrack {

std::string format_location(const SourceLocation& where) {
  std::string out = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) out += ":" + std::to_string(where.line);
  if (!where.key.empty()) out += ": " + where.key;
  return out;
}

InputError::InputError(SourceLocation where, std::string message)
    : std::runtime_error(format_location(where) + ": " + message),
      where_(std::move(where)),
      message_(std::move(message)) {}

}  // namespace cotrack
