# Google Benchmark suite (built by default with the project, not part of ctest): see
# docs/performance.md and scripts/bench.sh.
find_package(benchmark REQUIRED)
find_package(orocos_kdl QUIET)

# Shared scenarios, compiled once for the benchmark and the callgrind driver.
add_library(eacik_bench_common STATIC bench_common.cpp)
target_link_libraries(eacik_bench_common PUBLIC eacik_instances PRIVATE eacik_warnings)
target_compile_definitions(eacik_bench_common PUBLIC EACIK_MODEL_DIR="${EACIK_MODEL_DIR}")

# One new solver instantiation per bench_scaling_*_N.cpp, so that they compile in parallel.
add_executable(eacik_bench bench_kinematics.cpp bench_solvers.cpp bench_solve_only.cpp
                           bench_scaling.cpp bench_scaling_eacik_4.cpp bench_scaling_eacik_16.cpp
                           bench_scaling_znn_4.cpp bench_scaling_znn_16.cpp)
target_link_libraries(eacik_bench PRIVATE eacik_bench_common eacik_warnings benchmark::benchmark_main)
if(orocos_kdl_FOUND)
  target_sources(eacik_bench PRIVATE bench_kdl.cpp)
  target_include_directories(eacik_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_include_directories(eacik_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # kdl_tree.hpp
  target_link_libraries(eacik_bench PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
else()
  message(STATUS "Orocos KDL not found: BM_KdlTreeIkVelWdls is not built "
                 "(install liborocos-kdl-dev, as scripts/setup.sh does)")
endif()

# Tiny driver for valgrind --tool=callgrind (scripts/bench.sh).
add_executable(bench_callgrind bench_callgrind.cpp)
target_link_libraries(bench_callgrind PRIVATE eacik_bench_common eacik_warnings)
