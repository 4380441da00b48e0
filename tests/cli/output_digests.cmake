# The output digest test (issue 18): `cotrack run` on the paper, fleet200 and a lossy run for
# both engines, and a triggered run for the general simulator, and two studies (a sweep, a
# comparison; issue 19 §4), each output file compared by
# SHA-256 with tests/cli/data/output_digests.json. A refactoring that claims "no output
# changes" is held to it bit for bit; a change that means to change outputs updates the file
# (run this script with -DWRITE=<file> to print the digests there) and says why in its commit.
#
#   cmake -DCLI=<cotrack> -DSOURCE_DIR=<repository> -DWORK_DIR=<scratch folder>
#         [-DWRITE=<json to write instead of comparing>] -P output_digests.cmake
#
# The runs start in SOURCE_DIR with relative paths, because summary.json records the scenario's
# path as given ("scenarios/fleet200.yaml"). The digests were taken with the optimised build
# (-O2) on x86-64 with Debian's libm. The sanitize build (-O1) is expected to give the same
# bytes (baseline x86-64 has no FMA to contract into, no -ffast-math, and the AVX sin/cos is
# chosen at run time in both), but that was not yet measured: if it differs, register the
# test for the default preset only (tests/cli/extra.cmake) and say so there.

cmake_minimum_required(VERSION 3.25)
foreach(var CLI SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "output_digests.cmake: -D${var}=... is required")
  endif()
endforeach()
set(DIGESTS ${SOURCE_DIR}/tests/cli/data/output_digests.json)

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# name | arguments of `cotrack run` (a list), the output folder added.
set(RUNS paper-general paper-fleet fleet200-general fleet200-fleet lossy-general lossy-fleet trigger-general)
set(ARGS_paper-general --engine general)
set(ARGS_paper-fleet --engine fleet)
set(ARGS_fleet200-general scenarios/fleet200.yaml --engine general)
set(ARGS_fleet200-fleet scenarios/fleet200.yaml --engine fleet)
set(ARGS_lossy-general --engine general --set network.loss=0.3 --set seed=1)
set(ARGS_lossy-fleet --engine fleet --set network.loss=0.3 --set seed=1)
set(ARGS_trigger-general --engine general --set "controller.trigger={rule: threshold, c0: 0.01, predictor: leader}")

set(found "")
foreach(run IN LISTS RUNS)
  execute_process(COMMAND ${CLI} run ${ARGS_${run}} --out ${WORK_DIR}/${run}
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "cotrack run ${ARGS_${run}}: exit ${status}\n${out}${err}")
  endif()
  file(GLOB files RELATIVE ${WORK_DIR} ${WORK_DIR}/${run}/*)
  list(APPEND found ${files})
endforeach()

# The studies' CSVs, whose numbers come from the same formatter as the runs' (io/csv.hpp):
# a sweep over T0 and a comparison of the four laws on the paper's example, 20 s.
set(STUDIES sweep compare)
set(ARGS_sweep sweep --param controller.period=0.02:0.5:3 --set simulation.t_final=20 --out ${WORK_DIR}/sweep/sweep.csv)
set(ARGS_compare compare --set simulation.t_final=20 --out ${WORK_DIR}/compare)
file(MAKE_DIRECTORY ${WORK_DIR}/sweep)
foreach(study IN LISTS STUDIES)
  execute_process(COMMAND ${CLI} ${ARGS_${study}}
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "cotrack ${ARGS_${study}}: exit ${status}\n${out}${err}")
  endif()
  file(GLOB files RELATIVE ${WORK_DIR} ${WORK_DIR}/${study}/*)
  list(APPEND found ${files})
endforeach()
list(SORT found)

if(DEFINED WRITE)
  set(json "{\n")
  set(first TRUE)
  foreach(f IN LISTS found)
    file(SHA256 ${WORK_DIR}/${f} sha)
    if(NOT first)
      string(APPEND json ",\n")
    endif()
    set(first FALSE)
    string(APPEND json "  \"${f}\": \"${sha}\"")
  endforeach()
  string(APPEND json "\n}\n")
  file(WRITE ${WRITE} "${json}")
  message(STATUS "wrote the digests of ${WORK_DIR} to ${WRITE}")
  return()
endif()

file(READ ${DIGESTS} json)
string(JSON count LENGTH "${json}")
set(expected "")
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON key MEMBER "${json}" ${i})
  list(APPEND expected ${key})
endforeach()
list(SORT expected)

set(failures "")
if(NOT found STREQUAL expected)
  string(APPEND failures "the runs wrote the files\n  ${found}\nwhere the digests name\n  ${expected}\n")
endif()
foreach(f IN LISTS found)
  if(NOT f IN_LIST expected)
    continue()
  endif()
  file(SHA256 ${WORK_DIR}/${f} sha)
  string(JSON want GET "${json}" "${f}")
  if(NOT sha STREQUAL want)
    string(APPEND failures "${f}: sha256 ${sha}, expected ${want}\n")
  endif()
endforeach()
if(failures)
  message(FATAL_ERROR "output digests differ (outputs in ${WORK_DIR}):\n${failures}")
endif()
list(LENGTH found n)
message(STATUS "${n} output files match their digests")
