# The Python bindings: the extension _eacik and the pure-Python package around it, laid out in
# ${CMAKE_CURRENT_BINARY_DIR}/eacik so that PYTHONPATH=<build>/python imports it from the build tree.
set(EACIK_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/eacik)

# NO_EXTRAS: no link-time optimization (the solvers are in libeacik already) and no strip.
pybind11_add_module(_eacik MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(_eacik PRIVATE eacik eacik_paper eacik_warnings)
set_target_properties(_eacik PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${EACIK_PYTHON_PACKAGE_DIR}
                                        CXX_EXTENSIONS OFF CXX_VISIBILITY_PRESET hidden
                                        VISIBILITY_INLINES_HIDDEN ON)
# libeacik's symbols kept local to the module: else every call between the solver's functions
# goes through the PLT, as if another library could replace them (a step about 5 % slower than
# the same code in an executable).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
  target_link_options(_eacik PRIVATE -Wl,--exclude-libs,ALL)
endif()

set(EACIK_PYTHON_FILES eacik/__init__.py eacik/_eacik.pyi eacik/py.typed)
set(_copied)
foreach(f ${EACIK_PYTHON_FILES})
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f}
                             ${CMAKE_CURRENT_BINARY_DIR}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND _copied ${CMAKE_CURRENT_BINARY_DIR}/${f})
endforeach()
add_custom_target(eacik_python_files DEPENDS ${_copied})
add_dependencies(_eacik eacik_python_files)

# Installed where the interpreter looks under the prefix: its platlib relative to its prefix
# (Debian: lib/python3.11/dist-packages, on sys.path under /usr/local and /usr).
if(NOT DEFINED EACIK_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import sys, sysconfig; p = sysconfig.get_path('platlib'); b = [x for x in (sys.prefix + '/local', sys.prefix) if p.startswith(x + '/')]; print(p[len(b[0]) + 1:] if b else p)"
    OUTPUT_VARIABLE _platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(EACIK_PYTHON_INSTALL_DIR ${_platlib} CACHE PATH
      "Where cmake --install puts the eacik Python package, relative to the prefix")
endif()
install(TARGETS _eacik LIBRARY DESTINATION ${EACIK_PYTHON_INSTALL_DIR}/eacik)
install(FILES ${EACIK_PYTHON_FILES} DESTINATION ${EACIK_PYTHON_INSTALL_DIR}/eacik)

# The pytest suite (tests/), with the C++ program it compares the Python step with.
if(EACIK_BUILD_TESTS)
  add_executable(eacik_python_reference tests/section4_reference.cpp)
  target_link_libraries(eacik_python_reference PRIVATE eacik eacik_paper eacik_warnings)
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;EACIK_PYTHON_REFERENCE=$<TARGET_FILE:eacik_python_reference>;EACIK_MODEL_DIR=${EACIK_MODEL_DIR}"
    SKIP_RETURN_CODE 77
    TIMEOUT 300)
  # cmake --install into a scratch prefix, then the package imported from there alone (-P: not
  # from the working directory) builds a solver and steps it.
  set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/install_test)
  set(_check "import sys, eacik, numpy as np; p = '${_prefix}/${EACIK_PYTHON_INSTALL_DIR}'; assert eacik.__file__.startswith(p), eacik.__file__; m = eacik.load_urdf('${EACIK_MODEL_DIR}/humanoid_upper_body_22dof.urdf'); ik = eacik.EacIk(m, eacik.make_dual_arm_topology(m, 'base_link', 'left_tool', 'right_tool')); o = ik.step(np.zeros(3), np.zeros(3), np.eye(4), np.eye(4)); assert np.isfinite(o.command_position).all(); print('installed eacik at', p)")
  add_test(NAME python_installed
           COMMAND sh -c "rm -rf '${_prefix}' && '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${_prefix}' > /dev/null && PYTHONPATH='${_prefix}/${EACIK_PYTHON_INSTALL_DIR}' PYTHONDONTWRITEBYTECODE=1 '${Python3_EXECUTABLE}' -P -c \"${_check}\"")
  set_tests_properties(python_installed PROPERTIES TIMEOUT 120)
endif()
