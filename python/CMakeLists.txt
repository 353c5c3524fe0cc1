# The Python package reebshape: the pybind11 module _reebshape and the pure-Python part, laid out
# in ${CMAKE_BINARY_DIR}/python/reebshape so that `PYTHONPATH=build/python /usr/bin/python3 -c
# "import reebshape"` works from the build tree. Python3 and pybind11 are found by the top file.

set(REEBSHAPE_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/reebshape)

# NO_EXTRAS: no LTO of the module (the static libraries are not LTO objects, and it only slows
# the link) and no strip.
pybind11_add_module(_reebshape MODULE NO_EXTRAS src/module.cpp src/retrieval.cpp)
# retrieval.cpp: signatures, matching and the shape library (retrieval and index).
target_link_libraries(_reebshape PRIVATE reebshape reebshape::retrieval reebshape::index nlohmann_json::nlohmann_json
                                         fmt::fmt)
# Glue code, as the CLI: -O1 (the time is spent in the library).
target_compile_options(_reebshape PRIVATE ${REEBSHAPE_WARNINGS} ${REEBSHAPE_GLUE_OPTIMIZATION})
target_compile_definitions(_reebshape PRIVATE REEBSHAPE_HAVE_RENDER=$<BOOL:${REEBSHAPE_RENDER}>
                                              REEBSHAPE_VERSION="${PROJECT_VERSION}")
set_target_properties(_reebshape PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${REEBSHAPE_PYTHON_PACKAGE_DIR})

# The pure-Python files, copied next to the module (again whenever they change).
set(_python_sources reebshape/__init__.py)
foreach(_f IN LISTS _python_sources)
  configure_file(${_f} ${CMAKE_BINARY_DIR}/python/${_f} COPYONLY)
endforeach()

# cmake --install: Debian's layout (/usr/lib/python3/dist-packages) under the prefix; with another
# prefix, put ${prefix}/${REEBSHAPE_PYTHON_INSTALL_DIR} on PYTHONPATH.
set(REEBSHAPE_PYTHON_INSTALL_DIR "lib/python3/dist-packages"
    CACHE STRING "Where cmake --install puts the Python package reebshape, relative to the prefix")
install(TARGETS _reebshape LIBRARY DESTINATION ${REEBSHAPE_PYTHON_INSTALL_DIR}/reebshape COMPONENT python)
foreach(_f IN LISTS _python_sources)
  install(FILES ${_f} DESTINATION ${REEBSHAPE_PYTHON_INSTALL_DIR}/reebshape COMPONENT python)
endforeach()

if(REEBSHAPE_BUILD_TESTS)
  # The pytest suite (tests/python), against the build tree's package and CLI. -p no:cacheprovider:
  # no .pytest_cache in the source tree.
  add_test(NAME PythonBindings
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(PythonBindings PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;REEBSHAPE_CLI=$<TARGET_FILE:reebshape_cli>;REEBSHAPE_SOURCE_DIR=${PROJECT_SOURCE_DIR};REEBSHAPE_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/test_tmp")
endif()

# The overhead of the Python call over the C++ call (bench/run_python.sh builds and runs it).
add_executable(bench_python_overhead EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/bench/python_overhead.cpp)
target_compile_options(bench_python_overhead PRIVATE ${REEBSHAPE_WARNINGS})
target_link_libraries(bench_python_overhead PRIVATE reebshape)
