// The one number format of every CSV (io/csv.hpp): the shortest text that reads back.

#include "cotrack/csv.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "cotrack/random/splitmix.hpp"

namespace cotrack {
namespace {

double read_back(const std::string& text) {
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  EXPECT_EQ(r.ptr, text.data() + text.size()) << text;
  return v;
}

TEST(CsvNumber, IsTheShortestTextThatReadsBack) {
  EXPECT_EQ(csv_number(0.05), "0.05");
  EXPECT_EQ(csv_number(0.1), "0.1");
  EXPECT_EQ(csv_number(1e-12), "1e-12");
  EXPECT_EQ(csv_number(2.0), "2");
  EXPECT_EQ(csv_number(-6.25), "-6.25");
  EXPECT_EQ(csv_number(std::nan("")), "nan");
  EXPECT_EQ(csv_number(HUGE_VAL), "inf");
  EXPECT_EQ(csv_number(-HUGE_VAL), "-inf");
  // Random doubles of every magnitude: the text reads back to the same bits, and no text of
  // fewer significant digits does (%.{d-1}g, d the text's significant digits).
  SplitMix64 rng(19);
  for (int k = 0; k < 20000; ++k) {
    const double v = (rng.uniform() - 0.5) * std::pow(10.0, static_cast<int>(rng.uniform() * 40) - 20);
    const std::string text = csv_number(v);
    ASSERT_EQ(read_back(text), v) << text;
    std::string mantissa;  // the significant digits: no sign, point, leading or trailing zeros
    for (char c : text.substr(0, text.find('e')))
      if (c >= '0' && c <= '9' && !(c == '0' && mantissa.empty())) mantissa += c;
    while (!mantissa.empty() && mantissa.back() == '0') mantissa.pop_back();
    const std::size_t digits = mantissa.size();
    if (digits <= 1) continue;
    char shorter[400];
    std::snprintf(shorter, sizeof shorter, "%.*g", static_cast<int>(digits) - 1, v);
    EXPECT_NE(read_back(shorter), v) << text << " vs " << shorter;
  }
}

TEST(CsvRow, JoinsFieldsWithCommasAndEmptyOptionals) {
  EXPECT_EQ(csv_row(std::string("sampled"), 3, 0.05, std::optional<double>(), std::optional<double>(1.5), true, false),
            "sampled,3,0.05,,1.5,1,0\n");
  std::string out = "x\n";
  append_csv_row(out, 0.1, std::uint64_t{18446744073709551615u});
  EXPECT_EQ(out, "x\n0.1,18446744073709551615\n");
}

}  // namespace
}  // namespace cotrack
