# Benchmarks (never timed unit tests): Google Benchmark for the core and the fleet engine,
# and the large-fleet driver used by scripts/bench.
add_executable(cotrack_bench core_bench.cpp)
target_link_libraries(cotrack_bench PRIVATE cotrack benchmark::benchmark)
target_include_directories(cotrack_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)

add_executable(cotrack_fleet_run fleet_run.cpp)
target_link_libraries(cotrack_fleet_run PRIVATE cotrack CLI11::CLI11)
target_include_directories(cotrack_fleet_run PRIVATE ${PROJECT_SOURCE_DIR}/tests)
