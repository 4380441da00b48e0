#pragma once
// A fresh folder under the system's temporary directory for one test, removed with everything
// in it when the test's scope ends.

#include <stdlib.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace cotrack::testing {

class ScratchDir {
 public:
  /// `prefix`: the folder's name before mkdtemp's six random characters.
  explicit ScratchDir(const std::string& prefix = "cotrack-test") {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    dir_ = ::mkdtemp(pattern.data());
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

}  // namespace cotrack::testing
