// Resuming a sweep: which rows of a CSV written by an interrupted study are kept.
// Apart from the rest of the study, so that it can be fuzzed alone (tests/fuzz).

#include <algorithm>
#include <charconv>
#include <climits>

#include "cotrack/study/sweep.hpp"

namespace cotrack {

ResumePoint resume_point(std::string_view text, const std::string& path, const std::string& header,
                         std::size_t shard_runs, std::size_t shard, std::size_t shards) {
  ResumePoint at;
  bool first = true;
  std::size_t offset = 0;
  while (offset < text.size()) {
    const std::size_t end = text.find('\n', offset);
    if (end == std::string_view::npos) break;  // no newline: a partial line, dropped
    const std::string_view line = text.substr(offset, end - offset);
    offset = end + 1;
    if (first) {
      if (line != header)
        throw InputError({path, 1, "--resume"},
                         "the file's header does not match this sweep: expected \"" + header + "\"");
      first = false;
      at.keep_bytes = offset;
      continue;
    }
    const auto comma = line.find(',');
    std::size_t r = 0;
    const auto [p, ec] = std::from_chars(line.data(), line.data() + (comma == std::string_view::npos ? 0 : comma), r);
    if (comma == std::string_view::npos || ec != std::errc() || at.done >= shard_runs ||
        r != shard + at.done * shards)
      throw InputError({path, static_cast<int>(std::min<std::size_t>(at.done + 2, INT_MAX)), "--resume"},
                       "this row is not the next run of this sweep (was it written by another study or shard?)");
    ++at.done;
    at.keep_bytes = offset;
  }
  if (first) at.keep_bytes = 0;  // empty or header-less partial file: start over
  return at;
}

}  // namespace cotrack
