# A project outside eacik, built against the installed package.
cmake_minimum_required(VERSION 3.22)
project(eacik_consumer LANGUAGES CXX)
find_package(eacik REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE eacik::eacik)
target_compile_definitions(consumer PRIVATE EACIK_MODEL="${eacik_MODEL_DIR}/humanoid_upper_body_22dof.urdf")
# The same solver through the light header <eacik/dynamic.hpp>.
add_executable(consumer_dynamic dynamic.cpp)
target_link_libraries(consumer_dynamic PRIVATE eacik::eacik)
target_compile_definitions(consumer_dynamic PRIVATE EACIK_MODEL="${eacik_MODEL_DIR}/humanoid_upper_body_22dof.urdf")
# A float solver through <eacik/float.hpp>.
add_executable(consumer_float float.cpp)
target_link_libraries(consumer_float PRIVATE eacik::eacik)
target_compile_definitions(consumer_float PRIVATE EACIK_MODEL="${eacik_MODEL_DIR}/humanoid_upper_body_22dof.urdf")
