function(eacik_add_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE eacik_instances eacik_warnings)
  target_compile_definitions(${name} PRIVATE EACIK_MODEL_DIR="${EACIK_MODEL_DIR}")
endfunction()

eacik_add_example(model_info model_info.cpp)
eacik_add_example(controller_loop controller_loop.cpp)

# Reproduction of the paper's Sections 4-5 (docs/results.md).
eacik_add_example(paper_simulation paper_simulation.cpp)
eacik_add_example(noise_sweep noise_sweep.cpp)
eacik_add_example(gamma_sweep gamma_sweep.cpp)
eacik_add_example(circle_tracking circle_tracking.cpp)
eacik_add_example(square_transport square_transport.cpp)
