cmake_minimum_required(VERSION 3.22)
project(eacik VERSION 0.1.0 DESCRIPTION "Real-time bimanual inverse kinematics (EAC-IK)" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EACIK_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(EACIK_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(EACIK_BUILD_BENCHMARKS "Build the Google Benchmark suite" ${PROJECT_IS_TOP_LEVEL})
option(EACIK_WERROR "Treat warnings as errors on eacik's own targets" ${PROJECT_IS_TOP_LEVEL})
option(EACIK_BUILD_FUZZERS "Build the libFuzzer harness in fuzz/ (Clang only)" OFF)
set(EACIK_SANITIZE OFF CACHE STRING
    "Sanitizers for eacik's own targets, as for -fsanitize= (e.g. address,undefined); OFF for none")

# The Python bindings (python/) need pybind11 and the headers of the interpreter they are built
# for: /usr/bin/python3 when it exists (the system one, with Debian's NumPy), else the first found.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the bindings are built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
set(EACIK_PYTHON_DEFAULT OFF)
# Off in sanitized builds: an instrumented extension does not load into an uninstrumented interpreter.
if(pybind11_FOUND AND PROJECT_IS_TOP_LEVEL AND NOT EACIK_SANITIZE)
  set(EACIK_PYTHON_DEFAULT ON)
endif()
option(EACIK_BUILD_PYTHON "Build the Python bindings (python/)" ${EACIK_PYTHON_DEFAULT})
if(NOT pybind11_FOUND)
  message(STATUS "eacik: Python bindings not built: pybind11 or the Python 3 headers not found "
                 "(Debian: pybind11-dev python3-dev)")
  if(EACIK_BUILD_PYTHON)
    message(FATAL_ERROR "EACIK_BUILD_PYTHON is ON but pybind11 or the Python 3 headers are missing")
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)

# Warnings for the project's own targets only (never pushed onto users).
add_library(eacik_warnings INTERFACE)
target_compile_options(eacik_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${EACIK_WERROR}>:-Werror>)

# Sanitizers (EACIK_SANITIZE, the `asan` preset): compile and link flags for the same targets,
# carried by eacik_warnings, which every project target links. Errors are fatal (no recovery).
# System libraries (urdfdom, Orocos KDL, GoogleTest) stay uninstrumented.
add_library(eacik_sanitizers INTERFACE)
if(EACIK_SANITIZE)
  set(EACIK_SANITIZE_FLAGS -fsanitize=${EACIK_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_compile_options(eacik_sanitizers INTERFACE ${EACIK_SANITIZE_FLAGS})
  target_link_options(eacik_sanitizers INTERFACE ${EACIK_SANITIZE_FLAGS})
  message(STATUS "eacik: sanitizers ${EACIK_SANITIZE} on the project's targets")
endif()
target_link_libraries(eacik_warnings INTERFACE eacik_sanitizers)

# The library: URDF loading, topology and model, the dense decompositions of the sizes the solvers
# use (eacik/decompositions.hpp), and the precompiled solver instantiations that
# include/eacik/instances.hpp declares (src/instances/), installed with it so that a user's file
# that includes the headers does not instantiate the pipeline again.
file(GLOB EACIK_INSTANCE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/instances/*.cpp)
if(EACIK_SANITIZE)
  # The sanitizer build runs the memory-safety test set only (tests/CMakeLists.txt), which uses
  # none of these: a test that did would fail to link.
  list(FILTER EACIK_INSTANCE_SOURCES EXCLUDE
       REGEX "/(eac_euler_dynamic|znn_dynamic|eac_float_[a-z]+|euler_[a-z]+|float_[a-z_]+)\\.cpp$")
endif()
add_library(eacik src/model.cpp src/urdf.cpp src/topology.cpp src/xml_check.cpp
                  src/decompositions_eigen.cpp src/decompositions_ldlt.cpp
                  ${EACIK_INSTANCE_SOURCES})
add_library(eacik::eacik ALIAS eacik)
target_compile_features(eacik PUBLIC cxx_std_17)
set_target_properties(eacik PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON
                                       VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(eacik PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(eacik PUBLIC Eigen3::Eigen urdfdom::urdfdom_model PRIVATE $<BUILD_INTERFACE:eacik_warnings>)
# EIGEN_RUNTIME_NO_MALLOC arms Eigen's allocation check (an eigen_assert, so nothing where NDEBUG
# is defined) in the project's own build, for its no-allocation tests; every project target shares
# it through eacik (one definition everywhere), installed users do not get it.
target_compile_definitions(eacik PUBLIC $<BUILD_INTERFACE:EIGEN_RUNTIME_NO_MALLOC>)

# The paper's trajectories and posture (paper/eacik/paper.hpp), for the reproductions, tests and
# benchmarks: not part of the installed library.
add_library(eacik_paper INTERFACE)
target_include_directories(eacik_paper INTERFACE ${PROJECT_SOURCE_DIR}/paper)
target_link_libraries(eacik_paper INTERFACE eacik)

# What the project's own tests, examples and benchmarks link: the library and the paper's part.
add_library(eacik_instances INTERFACE)
target_link_libraries(eacik_instances INTERFACE eacik eacik_paper)

# Where the shipped models are, for examples and tests run from the build tree.
set(EACIK_MODEL_DIR "${PROJECT_SOURCE_DIR}/models" CACHE PATH "Directory of the URDF models used by tests and examples")

if(EACIK_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(EACIK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EACIK_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(EACIK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(EACIK_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Installation and the exported package.
install(TARGETS eacik EXPORT eacikTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/eacik DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/eacik/models FILES_MATCHING PATTERN "*.urdf")
set(EACIK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/eacik)
install(EXPORT eacikTargets NAMESPACE eacik:: DESTINATION ${EACIK_CMAKE_DIR})
configure_package_config_file(cmake/eacikConfig.cmake.in ${PROJECT_BINARY_DIR}/eacikConfig.cmake
                              INSTALL_DESTINATION ${EACIK_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/eacikConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/eacikConfig.cmake ${PROJECT_BINARY_DIR}/eacikConfigVersion.cmake
        DESTINATION ${EACIK_CMAKE_DIR})
