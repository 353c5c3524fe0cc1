find_package(GTest REQUIRED)
include(GoogleTest)

# Where the shared data sets live; tests that need them skip cleanly when absent.
set(REEBSHAPE_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of ../shared/data")

# One test executable per module: tests/<module>/*.cpp -> test_<module>.
function(reebshape_test module)
  cmake_parse_arguments(T "" "" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT _srcs)
    return()
  endif()
  foreach(_dep IN LISTS T_DEPS)  # a module switched off (REEBSHAPE_RENDER=OFF): no test of it
    if(_dep MATCHES "^reebshape::" AND NOT TARGET ${_dep})
      return()
    endif()
  endforeach()
  add_executable(test_${module} ${_srcs})
  target_compile_options(test_${module} PRIVATE ${REEBSHAPE_WARNINGS} ${REEBSHAPE_GLUE_OPTIMIZATION})
  target_precompile_headers(test_${module} PRIVATE <gtest/gtest.h>)
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${module} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE
    REEBSHAPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    REEBSHAPE_SHARED_DATA="${REEBSHAPE_SHARED_DATA}"
    REEBSHAPE_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    REEBSHAPE_CLI="$<TARGET_FILE:reebshape_cli>")
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

reebshape_test(mesh DEPS reebshape::mesh reebshape::eval)
reebshape_test(io DEPS reebshape::io)
reebshape_test(fields DEPS reebshape::fields reebshape::io)
reebshape_test(render DEPS reebshape::render reebshape::io)
reebshape_test(reeb DEPS reebshape::reeb reebshape::fields reebshape::io)
reebshape_test(skeleton DEPS reebshape::skeleton reebshape::fields reebshape::eval reebshape::pipeline)
reebshape_test(segment DEPS reebshape::segment reebshape::fields reebshape::eval reebshape::io)
reebshape_test(eval DEPS reebshape::eval reebshape::io)
reebshape_test(pipeline DEPS reebshape::pipeline)
reebshape_test(retrieval DEPS reebshape::retrieval reebshape::eval reebshape::io)
# The shape library (SQLite): blobs, schema, bad files, crash safety; ranking (retrieval/ranking.hpp).
reebshape_test(index DEPS reebshape::index)
# End-to-end tests of the command line (they run the built executable).
reebshape_test(cli DEPS reebshape nlohmann_json::nlohmann_json)
reebshape_test(dataset DEPS reebshape nlohmann_json::nlohmann_json)
if(TARGET test_cli)
  add_dependencies(test_cli reebshape_cli)
endif()
if(TARGET test_dataset)
  add_dependencies(test_dataset reebshape_cli)
endif()

# Our Reeb graph against VTK's vtkReebGraph: only when VTK 9 is installed (scripts/setup --peers);
# the default build and CI do not need it.
find_package(VTK 9.1 QUIET COMPONENTS CommonCore CommonDataModel)
if(VTK_FOUND)
  reebshape_test(reeb_vtk DEPS reebshape::reeb reebshape::fields reebshape::io ${VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS test_reeb_vtk MODULES ${VTK_LIBRARIES})
else()
  message(STATUS "VTK 9.1 not found: test_reeb_vtk is not built (scripts/setup --peers installs it)")
endif()

# The JSON Schemas of docs/formats against the CLI's real outputs, and its .vtp meshes parsed back
# (tests/formats; python3-jsonschema, skipped with exit 77 without it). About 5 s.
if(EXISTS /usr/bin/python3)
  add_test(NAME formats.schemas COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/formats/test_schemas.py)
  set_tests_properties(formats.schemas PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "REEBSHAPE_CLI=$<TARGET_FILE:reebshape_cli>;REEBSHAPE_SOURCE_DIR=${PROJECT_SOURCE_DIR};REEBSHAPE_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/formats")
endif()
