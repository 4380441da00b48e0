// Replays every file of a corpus through a fuzz target, as a regression test that needs no
// libFuzzer (g++ builds too): `cotrack_fuzz_replay TARGET PATH...`, PATH a file or a folder.
// A contract breach aborts inside the target; an input that takes more than a second fails.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "targets.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s TARGET PATH...\n", argv[0]);
    return 2;
  }
  const cotrack::fuzz::Target target = cotrack::fuzz::target_named(argv[1]);
  if (!target) {
    std::fprintf(stderr, "unknown target %s\n", argv[1]);
    return 2;
  }
  std::vector<std::filesystem::path> files;
  for (int i = 2; i < argc; ++i) {
    const std::filesystem::path p = argv[i];
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else {
      files.push_back(p);
    }
  }
  std::sort(files.begin(), files.end());
  int slow = 0;
  double worst = 0;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto start = std::chrono::steady_clock::now();
    target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    worst = std::max(worst, s);
    if (s > 1.0) {
      std::fprintf(stderr, "%s: %.3f s, over the 1 s bound\n", f.string().c_str(), s);
      ++slow;
    }
  }
  std::printf("%s: %zu inputs replayed, slowest %.3f s\n", argv[1], files.size(), worst);
  if (files.empty()) {
    std::fprintf(stderr, "no inputs found\n");
    return 1;
  }
  return slow ? 1 : 0;
}
