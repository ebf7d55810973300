# libFuzzer harness over the URDF loader, the dual-arm topology and the kinematics.
# Built only with -DEACIK_BUILD_FUZZERS=ON and Clang; run it with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "EACIK_BUILD_FUZZERS needs Clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                  "fuzz_urdf is not built (configure with -DCMAKE_CXX_COMPILER=clang++-14)")
  return()
endif()

# The library sources are compiled into the fuzzer with the sanitizers, instead of linking the
# uninstrumented `eacik` target. urdfdom, TinyXML and console_bridge stay uninstrumented.
file(GLOB EACIK_FUZZ_LIBRARY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
# The dense decompositions serve the solvers only, which the harness does not build.
list(FILTER EACIK_FUZZ_LIBRARY_SOURCES EXCLUDE REGEX "/decompositions_[a-z]+\\.cpp$")
set(EACIK_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

add_executable(fuzz_urdf fuzz_urdf.cpp ${EACIK_FUZZ_LIBRARY_SOURCES})
target_compile_features(fuzz_urdf PRIVATE cxx_std_17)
set_target_properties(fuzz_urdf PROPERTIES CXX_EXTENSIONS OFF)
target_include_directories(fuzz_urdf PRIVATE ${PROJECT_SOURCE_DIR}/include)
# -O1 -g whatever the build type; assertions (Eigen's, libstdc++'s) stay on.
target_compile_options(fuzz_urdf PRIVATE ${EACIK_FUZZ_FLAGS} -O1 -g -fno-omit-frame-pointer
                                         -UNDEBUG -D_GLIBCXX_ASSERTIONS -Wall -Wextra -Wpedantic)
target_link_options(fuzz_urdf PRIVATE ${EACIK_FUZZ_FLAGS})
target_link_libraries(fuzz_urdf PRIVATE urdfdom::urdfdom_model Eigen3::Eigen)
# Warnings are errors for the harness itself only: library sources belong to their owners.
if(EACIK_WERROR)
  set_source_files_properties(fuzz_urdf.cpp PROPERTIES COMPILE_OPTIONS -Werror)
endif()
