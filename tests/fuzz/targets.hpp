#pragma once
// The fuzz targets of docs/reliability.md: each takes arbitrary bytes and feeds them to one
// input reader of cotrack. The contract: the call returns a result or throws InputError,
// whose message is one line; it never crashes, hangs, leaks or throws anything else. A
// breach calls std::abort() after printing what happened, which libFuzzer (and the replay
// test, tests/fuzz/replay_main.cpp) reports with the input.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace cotrack::fuzz {

using Target = int (*)(const std::uint8_t* data, std::size_t size);

/// A scenario: the bytes up to the first NUL are the YAML text, each further NUL-separated
/// piece a --set KEY=VALUE override (load_scenario_text).
int scenario(const std::uint8_t* data, std::size_t size);
/// An expression of t (Expression::of_time), then evaluated at a few times.
int expression(const std::uint8_t* data, std::size_t size);
/// A graph file's text (parse_graph_text).
int graph_file(const std::uint8_t* data, std::size_t size);
/// A sweep's CSV found when resuming (resume_point), for a 2-shard study of 10 runs.
int sweep_resume(const std::uint8_t* data, std::size_t size);
/// A DDS sample as a reader receives it (tests/fuzz/wire_target.cpp): byte 0 picks the wire
/// type, the rest is its serialized form (runtime/cdr.hpp). Its contract differs: decode never
/// throws, it returns a message or a refusal.
int wire_message(const std::uint8_t* data, std::size_t size);

/// The target of a name ("scenario", ...), or nullptr.
Target target_named(std::string_view name);

}  // namespace cotrack::fuzz
