# A project that uses an installed restitution: cmake -DCMAKE_PREFIX_PATH=<prefix> ...
cmake_minimum_required(VERSION 3.25)
project(restitution_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(restitution 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE restitution::core)
