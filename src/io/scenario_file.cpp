// Scenario files: YAML text → validated Scenario, every user error located. This file holds
// the loader's stages and the guards around them; its parts are
//   scenario_schema   every key of the format (the unknown-key checks, the --set keys),
//   yaml_guard        the hostile-input scanner, run before yaml-cpp builds a tree,
//   scenario_overrides  --set KEY=VALUE: parsed, checked, applied to the tree,
//   yaml_reader       typed access to the tree with file, line and key,
//   scenario_sections the sections of the format, read into a Scenario,
//   message_text      how user text and numbers appear in messages.
//
// Three stages, in the order a user wants to hear about problems:
//   1. the --set overrides are parsed and checked against the schema (no file needed),
//   2. the text is parsed as YAML and the overrides are applied to the tree,
//   3. the tree is read section by section (scenario_sections.hpp says in which order).
// Errors inside a subtree set by an override are reported at file "--set", line 0. Around
// them: only regular files of at most ScenarioLimits::max_bytes are read, and whatever
// escapes the checks (an exception of yaml-cpp, of the library) becomes an InputError.

#include "cotrack/io/scenario_file.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <exception>

#include "message_text.hpp"
#include "scenario_overrides.hpp"
#include "scenario_schema.hpp"
#include "scenario_sections.hpp"
#include "yaml_guard.hpp"
#include "yaml_reader.hpp"

namespace cotrack {
namespace {

using namespace io_internal;

YAML::Node parse_document(std::string_view yaml, const std::string& source) {
  const std::string text(yaml);
  YAML::Node root;
  try {
    expect_one_document(text, source);
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // a net: DocumentScan stops far earlier
    fail_malformed(source, e.mark, "nested too deeply");
  } catch (const YAML::Exception& e) {
    fail_malformed(source, e.mark, e.msg, text);
  }
  if (!root.IsDefined() || root.IsNull())
    throw InputError({source, 0, ""}, "the scenario is empty; expected a scenario: a map with keys " +
                                          join(children_of(""), ", "));
  return root;
}

[[noreturn]] void fail_too_big(const std::string& source, std::uintmax_t bytes) {
  throw InputError({source, 0, ""},
                   "the scenario is " + std::to_string(bytes) + " bytes; scenario files are limited to " +
                       std::to_string(ScenarioLimits::max_bytes) + " bytes (1 MiB, docs/reliability.md)");
}

Scenario load_unchecked(std::string_view yaml, const std::string& source,
                        const std::vector<std::string>& override_texts, const LoadOptions& options) {
  if (yaml.size() > ScenarioLimits::max_bytes) fail_too_big(source, yaml.size());
  std::vector<Override> overrides;
  for (const std::string& text : override_texts) overrides.push_back(parse_override(text));
  YAML::Node root = parse_document(yaml, source);
  const Reader plain(source, {});
  plain.expect_map(root, "");  // the tree must be a map before overrides can go into it
  std::vector<std::string> set_keys;
  for (const Override& o : overrides) apply_override(root, o, set_keys, source);
  return read_scenario(Reader(source, set_keys, options), root, source);
}

/// Turns whatever escaped the checks into an InputError, so nothing foreign reaches the user.
template <typename F>
auto guarded(const std::string& source, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw InputError({source, e.mark.is_null() ? 0 : e.mark.line + 1, ""},
                     "cannot read the scenario: " + one_line(e.msg));
  } catch (const std::exception& e) {
    throw InputError({source, 0, ""}, "cannot read the scenario: " + one_line(e.what()));
  } catch (...) {
    throw InputError({source, 0, ""}, "cannot read the scenario: unknown error");
  }
}

/// What a file that is not a regular file is, for the message.
const char* kind_of_file(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

/// The file's text. Only regular files are read: it is opened without blocking (a FIFO
/// with no writer would block open() forever) and refused unless fstat says it is a
/// regular file (a FIFO, /dev/zero or a socket could be endless); at most
/// ScenarioLimits::max_bytes are read.
std::string read_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    throw InputError({path, 0, ""}, std::string("cannot open the scenario file: ") + std::strerror(error));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw InputError({path, 0, ""}, std::string("cannot open the scenario file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode))
    throw InputError({path, 0, ""}, "cannot open the scenario file: it is a directory");
  if (!S_ISREG(st.st_mode))
    throw InputError({path, 0, ""}, std::string("cannot read the scenario file: it is ") +
                                        kind_of_file(st.st_mode) + ", not a regular file");
  if (static_cast<std::uintmax_t>(st.st_size) > ScenarioLimits::max_bytes)
    fail_too_big(path, static_cast<std::uintmax_t>(st.st_size));
  std::string text(ScenarioLimits::max_bytes + 1, '\0');
  std::size_t size = 0;
  while (size < text.size()) {
    const ssize_t n = ::read(fd, text.data() + size, text.size() - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw InputError({path, 0, ""}, std::string("cannot read the scenario file: ") + std::strerror(errno));
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  if (size > ScenarioLimits::max_bytes) fail_too_big(path, size);  // it grew while read
  text.resize(size);
  return text;
}

}  // namespace

std::string read_scenario_file(const std::string& path) {
  return guarded(path, [&] { return read_file(path); });
}

std::string scenario_yaml(std::string_view yaml, const std::string& source_name,
                          const std::vector<std::string>& overrides) {
  return guarded(source_name, [&] {
    // Validated first, so what is written is a scenario the loader accepts.
    (void)load_unchecked(yaml, source_name, overrides, {});
    YAML::Node root = parse_document(yaml, source_name);
    std::vector<std::string> set_keys;
    for (const std::string& text : overrides) apply_override(root, parse_override(text), set_keys, source_name);
    YAML::Emitter out;
    out << root;
    return std::string(out.c_str()) + "\n";
  });
}

Scenario load_scenario_text(std::string_view yaml, const std::string& source_name,
                            const std::vector<std::string>& overrides, const LoadOptions& options) {
  return guarded(source_name, [&] { return load_unchecked(yaml, source_name, overrides, options); });
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides,
                            const LoadOptions& options) {
  return guarded(path, [&] { return load_unchecked(read_file(path), path, overrides, options); });
}

}  // namespace cotrack
