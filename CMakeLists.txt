cmake_minimum_required(VERSION 3.25)
project(reebshape VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The module libraries are static, and the Python module links them into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

option(REEBSHAPE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(REEBSHAPE_BUILD_BENCH "Build the benchmarks (needs OpenMesh)" OFF)
option(REEBSHAPE_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(REEBSHAPE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REEBSHAPE_TSAN "Build with ThreadSanitizer (clang; see tests/tsan/README.md)" OFF)

set(REEBSHAPE_WARNINGS -Wall -Wextra -Wpedantic)
if(REEBSHAPE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(REEBSHAPE_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(REEBSHAPE_TSAN)
  # Debian's oneTBB is not instrumented: its inline code is left uninstrumented too, and the
  # library's loops tell TSan their fork and join (src/reebshape/common/parallel.hpp).
  add_compile_options(-fsanitize=thread -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/tests/tsan/ignorelist.txt)
  add_link_options(-fsanitize=thread)
endif()

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(FastFloat REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(SQLite3 REQUIRED)  # the shape library (src/reebshape/index)
find_package(PkgConfig REQUIRED)
# SuiteSparse 5 on Debian 12 ships no CMake config: find CHOLMOD by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(SuiteSparse::CHOLMOD INTERFACE IMPORTED)
target_include_directories(SuiteSparse::CHOLMOD INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(SuiteSparse::CHOLMOD INTERFACE ${CHOLMOD_LIBRARY})

# Rendering is optional: the core builds without Embree and cairo. Modules listed in
# REEBSHAPE_DISABLED_MODULES are skipped by reebshape_module() and left out of the umbrella target.
find_package(embree 3 QUIET)
pkg_check_modules(CAIRO QUIET IMPORTED_TARGET cairo)
if(embree_FOUND AND CAIRO_FOUND)
  set(_render_default ON)
else()
  set(_render_default OFF)
endif()
option(REEBSHAPE_RENDER "Build the render module and the CLI's pictures (needs Embree 3 and cairo)" ${_render_default})
if(REEBSHAPE_RENDER AND NOT (embree_FOUND AND CAIRO_FOUND))
  message(FATAL_ERROR "REEBSHAPE_RENDER is ON but Embree 3 or cairo was not found (libembree-dev, libcairo2-dev)")
endif()
set(REEBSHAPE_DISABLED_MODULES "")
if(NOT REEBSHAPE_RENDER)
  list(APPEND REEBSHAPE_DISABLED_MODULES render)
endif()
message(STATUS "reebshape: rendering ${REEBSHAPE_RENDER}")

# Glue code (the CLI, the tests) is compiled at -O1 in optimized builds: it is not where the time
# goes when it runs, and -O3 doubles its compile time.
set(REEBSHAPE_GLUE_OPTIMIZATION $<$<CONFIG:Release,RelWithDebInfo>:-O1>)

# One static library per module, so that the dependency order of docs/ARCHITECTURE.md is
# enforced by the linker: a module may only link the modules above it.
function(reebshape_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  if(name IN_LIST REEBSHAPE_DISABLED_MODULES)
    return()
  endif()
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/reebshape/${name}/*.cpp)
  if(_srcs)
    add_library(reebshape_${name} STATIC ${_srcs})
    target_include_directories(reebshape_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
                                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_compile_options(reebshape_${name} PRIVATE ${REEBSHAPE_WARNINGS})
    target_link_libraries(reebshape_${name} PUBLIC ${M_DEPS})
  else()  # a module that is headers only (so far)
    add_library(reebshape_${name} INTERFACE)
    target_include_directories(reebshape_${name} INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
                                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(reebshape_${name} INTERFACE ${M_DEPS})
  endif()
  add_library(reebshape::${name} ALIAS reebshape_${name})
  # Installed as reebshape::<name>, like the alias; the install section at the end goes over this list.
  set_target_properties(reebshape_${name} PROPERTIES EXPORT_NAME ${name})
  target_compile_features(reebshape_${name} INTERFACE cxx_std_20)  # for consumers of the package
  set_property(GLOBAL APPEND PROPERTY REEBSHAPE_MODULES ${name})
endfunction()

reebshape_module(common DEPS fmt::fmt)
reebshape_module(mesh DEPS reebshape::common)
reebshape_module(fields DEPS reebshape::mesh Eigen3::Eigen SuiteSparse::CHOLMOD TBB::tbb)
reebshape_module(render DEPS reebshape::mesh embree PkgConfig::CAIRO stb Threads::Threads)
reebshape_module(reeb DEPS reebshape::mesh reebshape::fields)
reebshape_module(skeleton DEPS reebshape::reeb)
reebshape_module(segment DEPS reebshape::skeleton)
# Benchmark metrics (segmentation; retrieval next) and fixtures with a known answer.
reebshape_module(eval DEPS reebshape::segment)
reebshape_module(pipeline DEPS reebshape::segment FastFloat::fast_float)
# io writes and reads every result type (the versioned JSON formats, DOT, VTK), so it comes after
# the pipeline; no algorithm module uses it.
reebshape_module(io DEPS reebshape::pipeline ZLIB::ZLIB FastFloat::fast_float tinyobjloader::tinyobjloader_double
                 nlohmann_json::nlohmann_json)
# Retrieval by parts: Reeb chart unfolding, signatures, chart matching (after the pipeline, whose
# field and graph it stands on).
reebshape_module(retrieval DEPS reebshape::pipeline)
# The shape library: signatures in SQLite (at the edge, like io).
reebshape_module(index DEPS reebshape::retrieval reebshape::io SQLite::SQLite3 TBB::tbb)

# The whole core as one target for applications.
add_library(reebshape INTERFACE)
target_link_libraries(reebshape INTERFACE reebshape::common reebshape::mesh reebshape::fields reebshape::render reebshape::reeb reebshape::skeleton reebshape::segment reebshape::eval reebshape::pipeline reebshape::io reebshape::retrieval reebshape::index)

file(GLOB REEBSHAPE_CLI_SRCS CONFIGURE_DEPENDS apps/cli/*.cpp)
add_executable(reebshape_cli ${REEBSHAPE_CLI_SRCS})
set_target_properties(reebshape_cli PROPERTIES OUTPUT_NAME reebshape)
target_compile_options(reebshape_cli PRIVATE ${REEBSHAPE_WARNINGS} ${REEBSHAPE_GLUE_OPTIMIZATION})
# The CLI is glue around the library (which keeps -O3); most of its compile time is parsing and
# instantiating CLI11 and nlohmann-json, so they are precompiled once and the glue built at -O1.
target_precompile_headers(reebshape_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <fmt/format.h>)
target_link_libraries(reebshape_cli PRIVATE reebshape CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)

if(REEBSHAPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(REEBSHAPE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(REEBSHAPE_FUZZ)
  add_subdirectory(fuzz)
endif()

# Python bindings (python/): with Debian's /usr/bin/python3 (not whatever python3 is first on
# PATH) and pybind11; on by default when both are found, off in sanitizer and fuzz builds (the
# interpreter would need the sanitizer runtime preloaded).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND AND NOT REEBSHAPE_SANITIZE AND NOT REEBSHAPE_FUZZ)
  set(_python_default ON)
else()
  set(_python_default OFF)
endif()
option(REEBSHAPE_PYTHON "Build the Python module reebshape (needs pybind11-dev, python3-dev)" ${_python_default})
if(REEBSHAPE_PYTHON)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "REEBSHAPE_PYTHON is ON but Python 3 (python3-dev) or pybind11 (pybind11-dev) was not found")
  endif()
  add_subdirectory(python)
endif()
message(STATUS "reebshape: Python bindings ${REEBSHAPE_PYTHON} (${Python3_EXECUTABLE})")

# Modules switched off by an option (REEBSHAPE_DISABLED_MODULES) leave the umbrella target.
get_target_property(_umbrella reebshape INTERFACE_LINK_LIBRARIES)
foreach(_m IN LISTS REEBSHAPE_DISABLED_MODULES)
  list(REMOVE_ITEM _umbrella reebshape::${_m})
endforeach()
set_property(TARGET reebshape PROPERTY INTERFACE_LINK_LIBRARIES ${_umbrella})
# Without rendering the CLI leaves out its picture options (#if REEBSHAPE_HAVE_RENDER in apps/cli).
target_compile_definitions(reebshape_cli PRIVATE REEBSHAPE_HAVE_RENDER=$<BOOL:${REEBSHAPE_RENDER}>)

# The API reference (docs/Doxyfile), optional: `cmake --build <dir> --target docs` when Doxygen is
# installed (Debian: doxygen). HTML in <dir>/docs/html, warnings in <dir>/docs/doxygen-warnings.txt.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/docs
    COMMAND ${CMAKE_COMMAND} -E env REEBSHAPE_DOXYGEN_OUTPUT=${CMAKE_BINARY_DIR}/docs
            ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/Doxyfile
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Doxygen: API reference in ${CMAKE_BINARY_DIR}/docs/html"
    VERBATIM)
endif()

# cmake --install: headers, libraries, the CMake package and reebshape.pc (cmake/install.cmake).
include(cmake/install.cmake)
