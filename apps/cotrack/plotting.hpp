#pragma once
// Renders a run's figures by calling the Python package python/cotrack with Debian's
// interpreter. A missing package is reported with the apt-get line; the CSVs stay.

#include <filesystem>

namespace cotrack::cli {

/// Runs `/usr/bin/python3 -m cotrack.plot FOLDER`; returns true if it succeeded.
bool render_plots(const std::filesystem::path& folder);

/// Runs `/usr/bin/python3 -m MODULE FOLDER` (e.g. cotrack.plot.compare); true if it succeeded.
bool render_module(const char* module, const std::filesystem::path& folder);

}  // namespace cotrack::cli
