find_package(benchmark REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)

add_executable(bench_read bench_read.cpp)
target_compile_options(bench_read PRIVATE ${REEBSHAPE_WARNINGS})
target_link_libraries(bench_read PRIVATE reebshape benchmark::benchmark OpenMeshCore)

# Heat method geodesics against CGAL's Heat_method_3 (CGAL after OpenMesh: its Find modules
# would shadow others).
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)
add_executable(bench_heat bench_heat.cpp)
target_compile_options(bench_heat PRIVATE ${REEBSHAPE_WARNINGS})
target_link_libraries(bench_heat PRIVATE reebshape benchmark::benchmark CGAL::CGAL CGAL::Eigen3_support)

# Exact geodesics against CGAL's Surface_mesh_shortest_path (CGAL found above).
add_executable(bench_exact bench_exact.cpp)
target_compile_options(bench_exact PRIVATE ${REEBSHAPE_WARNINGS})
target_link_libraries(bench_exact PRIVATE reebshape benchmark::benchmark CGAL::CGAL)

# Reeb graph against VTK's vtkReebGraph (scripts/setup --peers installs VTK; without it
# bench_reeb times ours only). The VTK adapter is shared with tests/reeb_vtk.
find_package(VTK 9.1 QUIET COMPONENTS CommonCore CommonDataModel)
if(NOT DEFINED REEBSHAPE_SHARED_DATA)
  set(REEBSHAPE_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")
endif()
add_executable(bench_reeb bench_reeb.cpp)
target_compile_options(bench_reeb PRIVATE ${REEBSHAPE_WARNINGS})
target_include_directories(bench_reeb PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_reeb PRIVATE reebshape)
target_compile_definitions(bench_reeb PRIVATE
  REEBSHAPE_SHARED_DATA="${REEBSHAPE_SHARED_DATA}"
  REEBSHAPE_BENCH_DIR="${CMAKE_CURRENT_BINARY_DIR}")
if(VTK_FOUND)
  target_link_libraries(bench_reeb PRIVATE ${VTK_LIBRARIES})
  target_compile_definitions(bench_reeb PRIVATE REEBSHAPE_HAVE_VTK=1)
  vtk_module_autoinit(TARGETS bench_reeb MODULES ${VTK_LIBRARIES})
else()
  message(STATUS "VTK 9.1 not found: bench_reeb times reebshape only")
endif()

# Skeleton against CGAL's Mean_curvature_flow_skeletonization (CGAL and its Eigen support found
# above). bench/run_skeleton.sh runs it next to `reebshape skeleton` on the same mesh files.
add_executable(bench_skeleton_cgal bench_skeleton_cgal.cpp)
target_compile_options(bench_skeleton_cgal PRIVATE ${REEBSHAPE_WARNINGS})
# Only the reader and the mesh checks: not the whole core, so it builds while other modules change.
target_link_libraries(bench_skeleton_cgal PRIVATE reebshape::io reebshape::mesh CGAL::CGAL CGAL::Eigen3_support)

# Segmentation baseline: CGAL's SDF segmentation (Surface_mesh_segmentation, default parameters)
# over the Princeton benchmark models, one .seg per model. bench/run_segmentation.sh runs it.
add_executable(seg_cgal_sdf seg_cgal_sdf.cpp)
target_compile_options(seg_cgal_sdf PRIVATE ${REEBSHAPE_WARNINGS})
# Only the reader and the mesh type, like bench_skeleton_cgal.
target_link_libraries(seg_cgal_sdf PRIVATE reebshape::io reebshape::mesh CGAL::CGAL Threads::Threads)

# Retrieval at library scale: a library of variants of the development shapes and queries against
# it (bench/run_retrieval.sh runs it after the evaluation of the 200).
add_executable(bench_retrieval bench_retrieval.cpp)
target_compile_options(bench_retrieval PRIVATE ${REEBSHAPE_WARNINGS})
target_link_libraries(bench_retrieval PRIVATE reebshape TBB::tbb fmt::fmt)
