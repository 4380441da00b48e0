#include "plotting.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace cotrack::cli {
namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// Where python/cotrack lives: $COTRACK_PYTHONPATH, else the source tree it was built from.
std::string python_dir() {
  if (const char* env = std::getenv("COTRACK_PYTHONPATH")) return env;
  return COTRACK_PYTHON_DIR;
}

}  // namespace

bool render_plots(const std::filesystem::path& folder) { return render_module("cotrack.plot", folder); }

int run_python_module(const char* module, const std::vector<std::string>& args) {
  const char* python = "/usr/bin/python3";
  if (!std::filesystem::exists(python)) {
    std::fprintf(stderr,
                 "cotrack: cannot plot: %s not found; install Debian's packages:\n"
                 "  apt-get install python3 python3-numpy python3-matplotlib python3-pil\n",
                 python);
    return 1;
  }
  std::string cmd = "PYTHONPATH=" + shell_quote(python_dir()) + " " + python + " -m " + module;
  for (const std::string& arg : args) cmd += " " + shell_quote(arg);
  std::fflush(stdout);
  const int status = std::system(cmd.c_str());
  if (status == -1 || !WIFEXITED(status)) return 1;
  return WEXITSTATUS(status);
}

bool render_module(const char* module, const std::filesystem::path& folder) {
  const int status = run_python_module(module, {folder.string()});
  if (status != 0) {
    std::fprintf(stderr, "cotrack: plotting failed (status %d); the CSV outputs are in %s\n", status,
                 folder.c_str());
    return false;
  }
  return true;
}

}  // namespace cotrack::cli
