#pragma once
// Renders a run's figures by calling the Python package python/cotrack with Debian's
// interpreter. A missing package is reported with the apt-get line; the CSVs stay.

#include <filesystem>
#include <string>
#include <vector>

namespace cotrack::cli {

/// Runs `/usr/bin/python3 -m cotrack.plot FOLDER`; returns true if it succeeded.
bool render_plots(const std::filesystem::path& folder);

/// Runs `/usr/bin/python3 -m MODULE FOLDER` (e.g. cotrack.plot.compare); true if it succeeded.
bool render_module(const char* module, const std::filesystem::path& folder);

/// Runs `/usr/bin/python3 -m MODULE ARGS...` (each argument shell-quoted) and returns its
/// exit status: Python's own, or 1 if the interpreter is missing (said on stderr) or the
/// process was killed. `cotrack plot` maps it to cotrack's statuses.
int run_python_module(const char* module, const std::vector<std::string>& args);

}  // namespace cotrack::cli
