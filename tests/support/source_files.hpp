#pragma once
// Files of the source tree the tests read (COTRACK_SOURCE_DIR is set by tests/CMakeLists.txt).

#include <string>

namespace cotrack::testing {

#ifdef COTRACK_SOURCE_DIR
/// The paper's example as a scenario file.
inline const std::string kPaperYaml = std::string(COTRACK_SOURCE_DIR) + "/scenarios/paper.yaml";
#endif

}  // namespace cotrack::testing
