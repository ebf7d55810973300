# Google Benchmark suite (built by default with the project, not part of ctest): see
# docs/performance.md and scripts/bench.sh.
find_package(benchmark REQUIRED)
find_package(orocos_kdl QUIET)

# Shared scenarios, compiled once for the benchmark and the callgrind driver.
add_library(eacik_bench_common STATIC bench_common.cpp)
target_link_libraries(eacik_bench_common PUBLIC eacik_instances PRIVATE eacik_warnings)
target_compile_definitions(eacik_bench_common PUBLIC EACIK_MODEL_DIR="${EACIK_MODEL_DIR}")

add_executable(eacik_bench bench_kinematics.cpp bench_solvers.cpp bench_solve_only.cpp
                           bench_scaling.cpp bench_throughput.cpp bench_upper_body.cpp)
target_link_libraries(eacik_bench PRIVATE eacik_bench_common eacik_warnings benchmark::benchmark_main)

# Fixed-size scaling: bench_scaling_fixed.cpp compiled once per solver and arm length. na = 8 links
# the precompiled instantiations (the default build: it checks that the file compiles); every other
# size is a new solver instantiation of 20-50 s of compilation each. EACIK_BENCH_ALL_SIZES
# (scripts/bench.sh turns it on) adds na = 4, 6, 12 and 16 for every method, twelve more.
option(EACIK_BENCH_ALL_SIZES "Fixed-size scaling benchmarks at every arm length, DLS included" OFF)
set(eacik_scaling_fixed EacIk:EacIk:8 ZnnIk:Znn:8 DlsIk:Dls:8)
if(EACIK_BENCH_ALL_SIZES)
  foreach(na 4 6 12 16)
    list(APPEND eacik_scaling_fixed EacIk:EacIk:${na} ZnnIk:Znn:${na} DlsIk:Dls:${na})
  endforeach()
endif()
foreach(entry IN LISTS eacik_scaling_fixed)
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 solver)
  list(GET parts 1 name)
  list(GET parts 2 na)
  set(object eacik_bench_scaling_${name}_${na})
  # An object library: its benchmarks register themselves at static initialization, which a
  # static archive's unreferenced members would not do.
  add_library(${object} OBJECT bench_scaling_fixed.cpp)
  target_compile_definitions(${object} PRIVATE EACIK_SCALING_SOLVER=${solver}
                             EACIK_SCALING_NAME="${name}" EACIK_SCALING_NA=${na})
  target_link_libraries(${object} PRIVATE eacik_bench_common eacik_warnings benchmark::benchmark)
  target_sources(eacik_bench PRIVATE $<TARGET_OBJECTS:${object}>)
endforeach()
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
