#include "cotrack/io/staged_directory.hpp"

#include <unistd.h>

#include <system_error>

#include "cotrack/error.hpp"

namespace cotrack {

namespace fs = std::filesystem;

namespace {
[[noreturn]] void fail(const fs::path& target, const std::string& why) {
  throw InputError({target.string(), 0, "--out"},
                   "cannot write the output folder: " + why +
                       " (expected a folder that can be created and written)");
}
}  // namespace

StagedDirectory::StagedDirectory(fs::path target) : target_(std::move(target)) {
  if (target_.empty()) fail(target_, "empty path");
  std::error_code ec;
  const fs::path parent = fs::absolute(target_, ec).parent_path();
  if (ec) fail(target_, ec.message());
  fs::create_directories(parent, ec);
  if (ec) fail(target_, ec.message());
  if (fs::exists(target_) && !fs::is_directory(target_)) fail(target_, "it exists and is not a folder");
  staging_ = parent / ("." + target_.filename().string() + ".tmp-" + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec)
    fail(target_, ec ? ec.message() : std::string("could not create a temporary folder"));
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedDirectory::commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(target_)) {
    old = staging_;
    old += ".old";
    fs::rename(target_, old, ec);
    if (ec) fail(target_, "cannot replace the existing folder: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, target_, ec);
    fail(target_, "cannot move the output into place: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

fs::path StagedDirectory::as_committed(const fs::path& path) {
  const std::string folder = path.parent_path().filename().string();
  const std::string tag = ".tmp-" + std::to_string(::getpid());
  if (folder.size() > 1 + tag.size() && folder[0] == '.' &&
      folder.compare(folder.size() - tag.size(), tag.size(), tag) == 0)
    return path.parent_path().parent_path() / folder.substr(1, folder.size() - 1 - tag.size()) / path.filename();
  return path;
}

}  // namespace cotrack
