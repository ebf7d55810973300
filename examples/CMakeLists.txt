function(eacik_add_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE eacik_instances eacik_warnings)
  target_compile_definitions(${name} PRIVATE EACIK_MODEL_DIR="${EACIK_MODEL_DIR}")
endfunction()

eacik_add_example(model_info model_info.cpp)
eacik_add_example(controller_loop controller_loop.cpp)
# Both hands holding one object: the methods where the hands cannot both be tracked.
eacik_add_example(held_object held_object.cpp)
# Targets only a torso motion makes reachable: the torso given against the torso in the solve.
eacik_add_example(torso_lean torso_lean.cpp)

# Reproduction of the paper's Sections 4-5 (docs/results.md), on shared code compiled once.
add_library(eacik_repro STATIC common/reproduction.cpp common/run_json.cpp)
target_link_libraries(eacik_repro PUBLIC eacik_instances PRIVATE eacik_warnings)
target_compile_definitions(eacik_repro PRIVATE EACIK_MODEL_DIR="${EACIK_MODEL_DIR}")
foreach(program paper_simulation noise_sweep gamma_sweep circle_tracking square_transport)
  eacik_add_example(${program} ${program}.cpp)
  target_link_libraries(${program} PRIVATE eacik_repro)
endforeach()

# Closed loop in MuJoCo (Debian's libmujoco-dev): the commands driving a simulated robot with
# servos and a held box (docs/results.md, "Closed loop in MuJoCo"). Built by default where MuJoCo
# is found; its short run is a ctest (tests/CMakeLists.txt).
find_path(EACIK_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(EACIK_MUJOCO_LIBRARY mujoco)
set(EACIK_MUJOCO_DEFAULT OFF)
if(EACIK_MUJOCO_INCLUDE_DIR AND EACIK_MUJOCO_LIBRARY)
  set(EACIK_MUJOCO_DEFAULT ON)
endif()
option(EACIK_BUILD_MUJOCO "Build examples/mujoco_closed_loop (needs libmujoco-dev)"
       ${EACIK_MUJOCO_DEFAULT})
if(EACIK_BUILD_MUJOCO AND EACIK_MUJOCO_DEFAULT)
  eacik_add_example(mujoco_closed_loop mujoco_closed_loop.cpp)
  target_include_directories(mujoco_closed_loop SYSTEM PRIVATE ${EACIK_MUJOCO_INCLUDE_DIR})
  target_link_libraries(mujoco_closed_loop PRIVATE eacik_repro ${EACIK_MUJOCO_LIBRARY})
elseif(EACIK_BUILD_MUJOCO)
  message(FATAL_ERROR "EACIK_BUILD_MUJOCO is ON but MuJoCo (mujoco/mujoco.h, libmujoco) is not "
                      "found: install libmujoco-dev (scripts/setup.sh) or set it OFF")
elseif(NOT EACIK_MUJOCO_DEFAULT)
  message(STATUS "eacik: MuJoCo not found: examples/mujoco_closed_loop and its test are not built "
                 "(Debian: libmujoco-dev)")
endif()
