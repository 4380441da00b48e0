#pragma once
// Where `--mcap FILE` is written (cotrack run, cotrack launch): FILE itself, or, when FILE is
// in the command's output folder, the same name in that folder's staging copy — the commit
// that renames the staging folder onto the output folder would otherwise replace it.

#include <filesystem>
#include <string>

#include "cotrack/io/staged_directory.hpp"

namespace cotrack::cli {

inline std::filesystem::path mcap_path(const std::string& arg, const StagedDirectory& staged) {
  namespace fs = std::filesystem;
  const fs::path file(arg);
  if (fs::weakly_canonical(fs::absolute(file).parent_path()) == fs::weakly_canonical(fs::absolute(staged.target())))
    return staged.file(file.filename().string());
  return file;
}

}  // namespace cotrack::cli
