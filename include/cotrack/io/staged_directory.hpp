#pragma once
// An output folder that appears whole or not at all.
//
// Files are written into a hidden temporary sibling of the target folder; commit()
// renames it onto the target (replacing an earlier run's folder). If the run fails, the
// destructor removes the temporary folder, so a failed run never leaves half-written output.

#include <filesystem>
#include <string>

namespace cotrack {

class StagedDirectory {
 public:
  /// Creates the temporary folder next to `target` (creating missing parents). Throws
  /// InputError (file = the target, key "--out") if that is not possible.
  explicit StagedDirectory(std::filesystem::path target);
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  ~StagedDirectory();

  /// Path of `name` inside the temporary folder.
  std::filesystem::path file(const std::string& name) const { return staging_ / name; }
  const std::filesystem::path& target() const noexcept { return target_; }
  const std::filesystem::path& staging() const noexcept { return staging_; }

  /// Moves the folder into place. After this, target() holds the output.
  void commit();

  /// The path a file in a staging folder will have once committed (".out.tmp-PID/a.csv" →
  /// "out/a.csv"), for messages: the staging folder is gone when the user reads them.
  /// Other paths are returned as they are.
  static std::filesystem::path as_committed(const std::filesystem::path& path);

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace cotrack
