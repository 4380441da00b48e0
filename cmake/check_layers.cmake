# cmake -DCOTRACK_ROOT=<source dir> -P cmake/check_layers.cmake
#
# The layers of docs/design.md, bottom first: a file of a layer (src/<layer>, include/cotrack/<layer>,
# tests/<layer>) may include "cotrack/<other>/..." only for a layer at or below its own. runtime and
# view sit beside each other above io and use neither each other nor use. A top-level header
# (cotrack/error.hpp, the generated cotrack/embedded_scenarios.hpp) is the base: anyone may include it.
# apps/, python/ and bench/ stand on top and are not checked. Fails listing every include that
# runs the wrong way.
cmake_minimum_required(VERSION 3.25)
set(core random model leader graph control sim analysis study io use)
set(allowed "")
foreach(layer IN LISTS core)
  list(APPEND allowed ${layer})
  set(allowed_${layer} ${allowed})
endforeach()
set(allowed_runtime ${allowed_io} runtime)
set(allowed_view ${allowed_io} view)

set(wrong "")
foreach(layer IN LISTS core ITEMS runtime view)
  file(GLOB_RECURSE files
       ${COTRACK_ROOT}/src/${layer}/*.cpp ${COTRACK_ROOT}/src/${layer}/*.hpp
       ${COTRACK_ROOT}/include/cotrack/${layer}/*.hpp
       ${COTRACK_ROOT}/tests/${layer}/*.cpp ${COTRACK_ROOT}/tests/${layer}/*.hpp)
  foreach(file IN LISTS files)
    file(STRINGS ${file} includes REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]cotrack/[A-Za-z0-9_]+/")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[\"<]cotrack/([A-Za-z0-9_]+)/.*$" "\\1" used "${line}")
      if(NOT used IN_LIST allowed_${layer})
        file(RELATIVE_PATH rel ${COTRACK_ROOT} ${file})
        string(APPEND wrong "\n  ${rel} (${layer}) includes cotrack/${used}/: ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()
if(wrong)
  message(FATAL_ERROR "cotrack: an include runs up the layers (docs/design.md, \"Layers\"):${wrong}")
endif()
