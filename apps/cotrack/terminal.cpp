#include "terminal.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace cotrack::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double fraction) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100) && fraction < 1.0) return;
  // Short runs finish before a bar would help; only draw after half a second.
  if (now - start_ < std::chrono::milliseconds(500)) return;
  last_ = now;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int width = 30;
  const int filled = static_cast<int>(fraction * width);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r%s [%-*s] %3.0f%%  %.1f s", label_.c_str(), width,
               std::string(static_cast<std::size_t>(filled), '#').c_str(), 100.0 * fraction,
               elapsed);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (drawn_) {
    std::fprintf(stderr, "\r%*s\r", 60 + static_cast<int>(label_.size()), "");
    std::fflush(stderr);
    drawn_ = false;
  }
}

}  // namespace cotrack::cli
