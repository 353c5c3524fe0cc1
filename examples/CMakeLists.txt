# A consumer of the installed package (not part of the main build):
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<reebshape prefix> && cmake --build build-examples
cmake_minimum_required(VERSION 3.25)
project(reebshape_examples LANGUAGES CXX)

find_package(reebshape 0.1 REQUIRED)

add_executable(constrictions constrictions.cpp)
target_link_libraries(constrictions PRIVATE reebshape::reebshape)
