#pragma once
// Terminal helpers of the command line: progress bars on a TTY, nothing otherwise.

#include <chrono>
#include <string>

namespace cotrack::cli {

/// A one-line progress bar on stderr, redrawn at most 10 times a second, only when
/// stderr is a terminal (so logs and pipes stay clean).
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  void update(double fraction);
  void finish();

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace cotrack::cli
