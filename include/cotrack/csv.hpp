#pragma once
// (The lowest layer, cotrack_base: the study layer writes CSV too.)
// The one number format of every CSV cotrack writes (trajectory.csv, errors.csv, record.csv,
// lyapunov.csv, sampling.csv, the sweep's CSV, compare.csv, curves.csv): fmt's "{}", the
// shortest text that reads back as the same double (0.05, not 0.050000000000000003; 1e-12;
// 100000), "nan", "inf" and "-inf" for the values that are not finite. A row is its fields
// joined by commas and ended by '\n'; an empty std::optional is an empty field.

#include <fmt/format.h>

#include <concepts>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>

namespace cotrack {

inline void append_csv_field(std::string& out, double v) { fmt::format_to(std::back_inserter(out), "{}", v); }

template <std::integral I>
void append_csv_field(std::string& out, I v) {
  if constexpr (std::same_as<I, bool>) out += v ? '1' : '0';
  else fmt::format_to(std::back_inserter(out), "{}", v);
}

inline void append_csv_field(std::string& out, std::string_view text) { out += text; }
inline void append_csv_field(std::string& out, const std::string& text) { out += text; }
inline void append_csv_field(std::string& out, const char* text) { out += text; }

template <typename T>
void append_csv_field(std::string& out, const std::optional<T>& v) {
  if (v) append_csv_field(out, *v);
}

/// Appends one row: the fields joined by ',' and a '\n'.
template <typename First, typename... Rest>
void append_csv_row(std::string& out, const First& first, const Rest&... rest) {
  append_csv_field(out, first);
  ((out += ',', append_csv_field(out, rest)), ...);
  out += '\n';
}

template <typename... Fields>
std::string csv_row(const Fields&... fields) {
  std::string out;
  append_csv_row(out, fields...);
  return out;
}

/// One number as a CSV writes it.
inline std::string csv_number(double v) {
  std::string out;
  append_csv_field(out, v);
  return out;
}

}  // namespace cotrack
