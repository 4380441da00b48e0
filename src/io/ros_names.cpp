#include "cotrack/io/ros_names.hpp"

#include <cctype>

namespace cotrack {
namespace {

/// "" when every token of `path` (split at '/', none empty) is a ROS name token.
std::string tokens_problem(std::string_view path) {
  if (path.empty()) return "it is empty";
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    const std::string_view t = path.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start);
    if (t.empty()) return slash == std::string_view::npos ? "it ends with '/'" : "it has an empty name between two '/'";
    if (std::isdigit(static_cast<unsigned char>(t.front())))
      return "the name '" + std::string(t) + "' starts with a digit";
    for (std::size_t i = 0; i < t.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(t[i]);
      if (!(std::isalnum(c) || c == '_'))
        return std::string("'") + t[i] + "' is not allowed (letters, digits, single underscores and '/')";
      if (c == '_' && i > 0 && t[i - 1] == '_') return "the name '" + std::string(t) + "' has a double underscore";
    }
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return "";
}

}  // namespace

std::string ros_topic_problem(std::string_view name) {
  if (name.empty()) return "it is empty";
  if (name == "~") return "";
  if (name.front() == '~') {
    if (name.size() < 2 || name[1] != '/') return "'~' must be followed by '/'";
    return tokens_problem(name.substr(2));
  }
  if (name.front() == '/') return tokens_problem(name.substr(1));
  return tokens_problem(name);
}

std::string ros_namespace_problem(std::string_view name) {
  if (name == "/") return "";
  if (!name.empty() && name.front() == '~') return "a namespace cannot be private ('~')";
  return ros_topic_problem(name);
}

std::string tf_frame_problem(std::string_view name) {
  if (name.empty()) return "it is empty";
  if (name.front() == '/') return "a TF frame id does not start with '/' (tf2 refuses it)";
  for (const char c : name)
    if (std::isspace(static_cast<unsigned char>(c)) || !std::isprint(static_cast<unsigned char>(c)))
      return "a TF frame id has no spaces or control characters";
  return "";
}

}  // namespace cotrack
