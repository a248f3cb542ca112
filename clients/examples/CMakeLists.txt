# The examples of docs/clients.md as an integrator builds it: outside the Curbside tree, against
# the installed package. CTest package_out_of_tree_test builds and runs it that way.
#   cmake -S clients/examples -B build-example -DCMAKE_PREFIX_PATH=<Curbside's install prefix>
cmake_minimum_required(VERSION 3.25)
project(curbside_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Curbside 0.1 REQUIRED)
add_executable(publish_and_listen publish_and_listen.cpp)
target_link_libraries(publish_and_listen PRIVATE curbside::client)
add_executable(live_observations live_observations.cpp)
target_link_libraries(live_observations PRIVATE curbside::client)
