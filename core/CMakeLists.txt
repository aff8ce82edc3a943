# The crustfill core: a static library with one public header. No Emscripten
# flags here; wasm/CMakeLists.txt adds them to its own target.

set(CRUSTFILL_SRCS
  src/status.cpp
  src/halfedge.cpp

  # --- I/O, mesh structure, inspection ---
  src/io_text.cpp
  src/io_xyz.cpp
  src/io_ply.cpp
  src/io_obj.cpp
  src/io_off.cpp
  src/io_stl.cpp
  src/mesh_io.cpp
  src/inspect.cpp
  src/enclosed_volume.cpp
  src/vertex_normals.cpp

  # --- predicates and Delaunay ---
  src/predicates.cpp
  src/spatial_sort.cpp
  src/delaunay3d.cpp
  src/validate_tets.cpp
  src/circumcenter.cpp

  # --- reconstruction ---
  src/voronoi_poles.cpp
  src/cocone.cpp
  src/boundary_filter.cpp
  src/spatial_renumber.cpp
  src/manifold_extract.cpp
  src/advancing_front.cpp
  src/reconstruct.cpp

  # --- hole tracing and filling ---
  src/intersect.cpp
  src/patch_mesh.cpp
  src/boundary_loops.cpp
  src/ear_fill3d.cpp
  src/min_weight.cpp
  src/refine_fair.cpp
  src/fill_holes.cpp

)

add_library(crustfill STATIC ${CRUSTFILL_SRCS})
target_include_directories(crustfill
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(crustfill PRIVATE Eigen3::Eigen)
target_compile_options(crustfill PRIVATE -Wall -Wextra)
if(CRUSTFILL_DEBUG_ASSERTS OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_compile_definitions(crustfill PRIVATE CRUSTFILL_DEBUG=1)
endif()
# The predicates need IEEE double rounding with no fused multiply-add
# contraction: the error bounds assume it.
target_compile_options(crustfill PRIVATE -ffp-contract=off)
