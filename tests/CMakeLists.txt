find_package(GTest REQUIRED)
find_package(orocos_kdl QUIET)
include(GoogleTest)

# The headers every test file includes (test_util.hpp: GoogleTest, Eigen, the library), compiled
# once into a precompiled header that the test programs share: parsing them took about 5 s of each
# test file's compile. Not in the sanitizer build, where test_no_alloc defines a macro of its own
# and clang accepts a precompiled header only with the same macros.
if(NOT EACIK_SANITIZE)
  add_library(eacik_test_pch OBJECT pch.cpp)
  target_link_libraries(eacik_test_pch PRIVATE eacik_instances eacik_warnings GTest::gtest)
  target_include_directories(eacik_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(eacik_test_pch PRIVATE EACIK_MODEL_DIR="${EACIK_MODEL_DIR}"
                                                    EACIK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_precompile_headers(eacik_test_pch PRIVATE test_util.hpp)
  # The allocation counter replaces operator new: it includes nothing of the library.
  set_source_files_properties(count_new.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endif()

# One executable per file, linked with the library and its precompiled solver instances. COST
# (seconds, about) makes ctest start the file's tests first: the long ones then run beside the
# many short ones instead of after them.
function(eacik_add_test name)
  cmake_parse_arguments(ARG "" "COST" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE eacik_instances eacik_warnings GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE EACIK_MODEL_DIR="${EACIK_MODEL_DIR}"
                                           EACIK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET eacik_test_pch)
    target_precompile_headers(${name} REUSE_FROM eacik_test_pch)
  endif()
  if(ARG_COST)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES COST ${ARG_COST})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# Robot-like generated models (robot_generator.hpp) for the tests that use them.
add_library(eacik_test_robots STATIC robot_generator.cpp)
target_link_libraries(eacik_test_robots PRIVATE eacik_warnings)

# The memory-safety set: the parser, the topology, the kinematics, hostile inputs to every method,
# generated robots and the random stress of the step (test_no_alloc). The sanitizer build
# (EACIK_SANITIZE, the `asan` preset) builds and runs these only: the whole suite instrumented took
# most of CI's time (docs/reliability.md, "Sanitizers"); every test runs in the Release build.
eacik_add_test(test_urdf SOURCES test_urdf.cpp)
eacik_add_test(test_topology SOURCES test_topology.cpp)
eacik_add_test(test_kinematics SOURCES test_kinematics.cpp)
eacik_add_test(test_hostile SOURCES test_hostile.cpp)
eacik_add_test(test_generated_robots SOURCES test_generated_robots.cpp LIBS eacik_test_robots)
# The no-allocation tests count every heap allocation of the program (count_new.cpp): operator
# new replaced, and the malloc family wrapped by the linker in the program's objects and the static
# eacik library (NoAlloc.CountSeesTheLibrarysAllocations fails where that does not hold).
set(eacik_count_malloc -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=posix_memalign,--wrap=aligned_alloc)
eacik_add_test(test_no_alloc SOURCES test_no_alloc.cpp stress.cpp count_new.cpp COST 20)
target_link_options(test_no_alloc PRIVATE ${eacik_count_malloc})
if(EACIK_SANITIZE)
  # Instrumented, a step costs some thirty times as much: 10^3 steps per configuration, and the
  # stress test's 10^4 periods.
  target_compile_definitions(test_no_alloc PRIVATE EACIK_NO_ALLOC_STEPS=1000)
  return()
endif()

eacik_add_test(test_orientation SOURCES test_orientation.cpp)
eacik_add_test(test_eac_pieces SOURCES test_eac_pieces.cpp)
eacik_add_test(test_solver SOURCES test_solver.cpp)
eacik_add_test(test_baselines SOURCES test_baselines.cpp)
eacik_add_test(test_pipeline SOURCES test_pipeline.cpp)
eacik_add_test(test_sync SOURCES test_sync.cpp LIBS eacik_test_robots COST 140)
eacik_add_test(test_upper_body SOURCES test_upper_body.cpp LIBS eacik_test_robots COST 60)
eacik_add_test(test_model_margins SOURCES test_model_margins.cpp)
# The limit episodes: run-time sizes in double and float from the precompiled instances, one
# fixed size instantiated here (in a file of its own, which compiles in parallel).
eacik_add_test(test_episodes SOURCES test_episodes.cpp test_episodes_fixed.cpp
               test_episodes_float.cpp LIBS eacik_test_robots COST 60)
# The solver in float (precompiled, eacik/float.hpp).
eacik_add_test(test_float SOURCES test_float.cpp count_new.cpp)
target_link_options(test_float PRIVATE ${eacik_count_malloc})

if(orocos_kdl_FOUND)
  eacik_add_test(test_kdl SOURCES test_kdl.cpp LIBS ${orocos_kdl_LIBRARIES})
  target_include_directories(test_kdl SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
else()
  message(WARNING "Orocos KDL not found: the KDL cross-check test is not built "
                  "(install liborocos-kdl-dev, as scripts/setup.sh does)")
endif()

# The consumer project, configured and built against the installed package with the same
# compiler.
add_test(NAME consumer_project
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -DBUILD_TYPE=$<CONFIG>
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(consumer_project PROPERTIES TIMEOUT 600)

# Reproduction programs (examples/, docs/results.md): short runs, then their CSV files checked.
if(TARGET paper_simulation)
  set(repro_dir ${PROJECT_BINARY_DIR}/repro_test)
  set(repro_table "method,e1p,e1a,e2p,e2a,eps3,runtime_ms")
  set(repro_drift "${repro_table},rel_p_max,rel_p_mean,rel_a_max,rel_a_mean")
  set(repro_series "t,p1r_x,p1r_y,p1r_z,p1_x,p1_y,p1_z,p2r_x,p2r_y,p2r_z,p2_x,p2_y,p2_z")
  string(APPEND repro_series ",e1p,e1a,e2p,e2a,eps3,rel_p,rel_a")
  foreach(j RANGE 1 16)
    string(APPEND repro_series ",q${j}")
  endforeach()
  add_test(NAME repro_paper_simulation
           COMMAND paper_simulation --duration 2 --repeats 1 --out ${repro_dir}/paper_simulation)
  add_test(NAME repro_noise_sweep COMMAND noise_sweep --duration 1 --out ${repro_dir})
  add_test(NAME repro_gamma_sweep COMMAND gamma_sweep --duration 1 --out ${repro_dir})
  add_test(NAME repro_circle_tracking
           COMMAND circle_tracking --duration 2 --repeats 1 --out ${repro_dir}/circle_tracking)
  add_test(NAME repro_square_transport
           COMMAND square_transport --duration 2 --repeats 1 --out ${repro_dir}/square_transport)
  add_test(NAME repro_held_object COMMAND held_object --out ${repro_dir}/held_object)
  add_test(NAME repro_torso_lean COMMAND torso_lean --out ${repro_dir}/torso_lean)
  foreach(p paper_simulation noise_sweep gamma_sweep circle_tracking square_transport held_object
          torso_lean)
    set_tests_properties(repro_${p} PROPERTIES TIMEOUT 300 FIXTURES_SETUP repro_${p})
  endforeach()
  set(held_table "case,method,phase,strain_p_max,strain_p_mean,strain_a_max,strain_a_mean")
  string(APPEND held_table ",command_strain_p_max,command_strain_a_max,left_p_max,left_p_mean")
  string(APPEND held_table ",right_p_max,right_p_mean,left_a_max,right_a_max,limited,degraded")
  string(APPEND held_table ",recover_s,finite,max_violation,max_speed_ratio")
  set(lean_table "method,phase,left_p,right_p,left_a,right_a,max_p,recover_s,limited,degraded")
  string(APPEND lean_table ",final_status,finite,max_violation,max_speed_ratio,torso_0,torso_1")
  string(APPEND lean_table ",torso_2")
  # The bound: after 2 s of Section 4 at SNR 55 dB the recommended EAC-IK sits near 3e-4 m at
  # theta_c (40 s: 3.1e-4); the injected noise alone is ~1e-3 m per channel and eac_paper's floor
  # is ~2e-3 m, so 1e-3 m fails if the feedforward or the timing convention breaks.
  set(repro_checks
      "paper_simulation/table1.csv|${repro_table}|4|eac_recommended|e1p|1e-3|paper_simulation"
      "paper_simulation/table1_theta.csv|${repro_table}|4||||paper_simulation"
      "paper_simulation/series_eac_recommended.csv|${repro_series}|100||||paper_simulation"
      "noise_sweep.csv|snr,method,e1p,e1a,e2p,e2a,eps3|15||||noise_sweep"
      "gamma_sweep.csv|gamma,method,e1p,e1a,e2p,e2a,eps3|15||||gamma_sweep"
      "circle_tracking/table2.csv|${repro_table}|4||||circle_tracking"
      "square_transport/table.csv|${repro_drift}|4||||square_transport"
      "held_object/table.csv|${held_table}|90||||held_object"
      "torso_lean/table.csv|${lean_table}|15||||torso_lean")
  set(i 0)
  foreach(check IN LISTS repro_checks)
    string(REPLACE "|" ";" c "${check}")
    list(GET c 0 file)
    list(GET c 1 header)
    list(GET c 2 rows)
    list(GET c 3 row)
    list(GET c 4 column)
    list(GET c 5 bound)
    list(GET c 6 fixture)
    set(extra)
    if(row)
      set(extra -DROW=${row} -DCOLUMN=${column} -DBOUND=${bound})
    endif()
    math(EXPR i "${i} + 1")
    add_test(NAME repro_check_${i}
             COMMAND ${CMAKE_COMMAND} -DCSV=${repro_dir}/${file} "-DHEADER=${header}"
                     -DMIN_ROWS=${rows} ${extra} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.cmake)
    set_tests_properties(repro_check_${i} PROPERTIES FIXTURES_REQUIRED repro_${fixture})
  endforeach()
  # The 3D viewer's page of the Section 4 run in headless Chromium (docs/viewer.md); skipped where
  # node, Chromium or the viewer's npm packages are missing. Not in a sanitizer build: the page
  # exercises no library code there that the Release run does not.
  if(NOT EACIK_SANITIZE)
  add_test(NAME viewer_browser
           COMMAND bash ${PROJECT_SOURCE_DIR}/viewer/test/run_browser_test.sh
                   ${repro_dir}/paper_simulation/run_eac_recommended.json
                   ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser)
  set_tests_properties(viewer_browser PROPERTIES FIXTURES_REQUIRED repro_paper_simulation
                                                 SKIP_RETURN_CODE 77 TIMEOUT 150)
  endif()
endif()

# The controller loop example, 1 s back to back and, on Linux, 0.2 s paced at 1 kHz: it exits
# non-zero when a period is rejected or a paced sleep fails.
if(TARGET controller_loop)
  add_test(NAME example_controller_loop COMMAND controller_loop 1)
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    add_test(NAME example_controller_loop_paced COMMAND controller_loop --paced 0.2)
  endif()
endif()

# The closed loop in MuJoCo (docs/results.md, "Closed loop in MuJoCo"): 0.5 s of every run after
# a 0.1 s hold. It exits non-zero when a simulation goes unstable, a joint leaves its range by more
# than 0.01 rad, or, with the shaped commands, a hand strays from the forward kinematics at its
# command by more than twice the servo lag (mujoco_closed_loop.cpp). The second test delivers the
# commands 40 ms late, a fault the check must report.
if(TARGET mujoco_closed_loop)
  add_test(NAME mujoco_closed_loop_short
           COMMAND mujoco_closed_loop --duration 0.5 --settle 0.1
                   --out ${PROJECT_BINARY_DIR}/mujoco_test)
  add_test(NAME mujoco_closed_loop_detects_delay
           COMMAND mujoco_closed_loop --path circle --duration 0.3 --delay 40 --threads 1
                   --out ${PROJECT_BINARY_DIR}/mujoco_test_delay)
  set_tests_properties(mujoco_closed_loop_short mujoco_closed_loop_detects_delay
                       PROPERTIES TIMEOUT 120)
  set_tests_properties(mujoco_closed_loop_detects_delay
                       PROPERTIES PASS_REGULAR_EXPRESSION "hand beyond the bound")
endif()
