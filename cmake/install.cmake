# `cmake --install`: the headers, the module libraries, the CMake package reebshape (targets
# reebshape::reebshape and reebshape::<module>), reebshape.pc and the CLI. Generic over the modules
# that reebshape_module() declared (the global property REEBSHAPE_MODULES), in their order.
include(CMakePackageConfigHelpers)

get_property(_modules GLOBAL PROPERTY REEBSHAPE_MODULES)
set(_config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/reebshape)

foreach(_m IN LISTS _modules)
  install(TARGETS reebshape_${_m} EXPORT reebshapeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  # detail.hpp is a module's private header (the render one includes Embree's and cairo's).
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/reebshape/${_m}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/reebshape/${_m}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "detail.hpp" EXCLUDE)
endforeach()
install(TARGETS reebshape EXPORT reebshapeTargets)
install(EXPORT reebshapeTargets NAMESPACE reebshape:: DESTINATION ${_config_dir})
if(TARGET reebshape_cli)
  install(TARGETS reebshape_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
endif()

# The libraries are static, so a consumer links what they link. Per external dependency of a
# module: "target|find_dependency() arguments|pkg-config". The last field is a package name for
# Requires, flags for Libs (starting with -), or - (headers only); a find field of - means the
# config file finds it in a block of its own (CHOLMOD has no CMake config on Debian 12; cairo is
# found through pkg-config).
set(_dependencies
  "fmt::fmt|fmt|fmt"
  "spdlog::spdlog|spdlog|spdlog"
  "ZLIB::ZLIB|ZLIB|zlib"
  "FastFloat::fast_float|FastFloat|-"
  "tinyobjloader::tinyobjloader_double|tinyobjloader|tinyobjloader_double"
  "nlohmann_json::nlohmann_json|nlohmann_json 3|nlohmann_json"
  "Eigen3::Eigen|Eigen3 3.3 NO_MODULE|eigen3"
  "TBB::tbb|TBB|tbb"
  "SuiteSparse::CHOLMOD|-|-lcholmod"
  "embree|embree 3|-lembree3"
  "PkgConfig::CAIRO|-|cairo"
  "stb|-|stb"
  "SQLite::SQLite3|SQLite3|sqlite3"
  "Threads::Threads|Threads|-pthread")

set(REEBSHAPE_FIND_DEPENDENCIES "")
set(REEBSHAPE_NEEDS_CHOLMOD FALSE)
set(REEBSHAPE_NEEDS_CAIRO FALSE)
set(_pc_requires "")
set(_pc_libs "")
set(_own_libs "")
foreach(_m IN LISTS _modules)
  get_target_property(_type reebshape_${_m} TYPE)
  if(_type STREQUAL "STATIC_LIBRARY")
    list(PREPEND _own_libs "-lreebshape_${_m}")  # a module after the ones it links
  endif()
  get_target_property(_deps reebshape_${_m} INTERFACE_LINK_LIBRARIES)
  if(NOT _deps)
    continue()
  endif()
  foreach(_d IN LISTS _deps)
    if(_d MATCHES "^reebshape::")
      continue()
    endif()
    set(_known FALSE)
    foreach(_entry IN LISTS _dependencies)
      if(NOT _entry MATCHES "^([^|]+)\\|([^|]+)\\|([^|]+)$" OR NOT CMAKE_MATCH_1 STREQUAL _d)
        continue()
      endif()
      set(_known TRUE)
      set(_find "${CMAKE_MATCH_2}")
      set(_pc "${CMAKE_MATCH_3}")
      if(_find STREQUAL "-")
        if(_d STREQUAL "SuiteSparse::CHOLMOD")
          set(REEBSHAPE_NEEDS_CHOLMOD TRUE)
        elseif(_d STREQUAL "PkgConfig::CAIRO")
          set(REEBSHAPE_NEEDS_CAIRO TRUE)
        endif()
      else()
        set(_line "find_dependency(${_find})\n")
        string(FIND "${REEBSHAPE_FIND_DEPENDENCIES}" "${_line}" _at)
        if(_at EQUAL -1)
          string(APPEND REEBSHAPE_FIND_DEPENDENCIES "${_line}")
        endif()
      endif()
      if(_pc MATCHES "^-l|^-pthread")
        list(APPEND _pc_libs "${_pc}")
      elseif(NOT _pc STREQUAL "-")
        list(APPEND _pc_requires "${_pc}")
      endif()
    endforeach()
    if(NOT _known)
      message(FATAL_ERROR "reebshape_${_m} links ${_d}: say in cmake/install.cmake (_dependencies) how an "
                          "installed reebshape finds it (CMake) and links it (pkg-config)")
    endif()
  endforeach()
endforeach()
list(REMOVE_DUPLICATES _pc_requires)
list(REMOVE_DUPLICATES _pc_libs)
list(JOIN _pc_requires ", " REEBSHAPE_PC_REQUIRES)
list(JOIN _pc_libs " " REEBSHAPE_PC_LIBS)
list(JOIN _own_libs " " REEBSHAPE_PC_OWN_LIBS)
list(JOIN _modules " " REEBSHAPE_INSTALLED_MODULES)

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/reebshapeConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/reebshapeConfig.cmake INSTALL_DESTINATION ${_config_dir})
# 0.x: a new minor version may break the interface.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/reebshapeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/reebshapeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/reebshapeConfigVersion.cmake
        DESTINATION ${_config_dir})

# reebshape.pc, relocatable: the prefix is found from the file's own place (so that
# `cmake --install build --prefix DIR` gives a working file).
set(_pc_dir ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(REEBSHAPE_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH _up /prefix/${_pc_dir} /prefix)
  string(REGEX REPLACE "/$" "" _up "${_up}")
  set(REEBSHAPE_PC_PREFIX "\${pcfiledir}/${_up}")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/reebshape.pc.in ${CMAKE_CURRENT_BINARY_DIR}/reebshape.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/reebshape.pc DESTINATION ${_pc_dir})
