# C++ tests: one GoogleTest executable per area, registered with CTest.
# Tests may include the core's private headers (core/src) to test a stage
# directly; the invariant checkers they use ship in the library itself.
find_package(GTest REQUIRED)
include(GoogleTest)

function(crustfill_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE crustfill GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -ffp-contract=off)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

crustfill_add_test(status_test status_test.cpp)

# --- I/O, mesh structure, inspection ---
crustfill_add_test(io_test io_test.cpp)
crustfill_add_test(io_fuzz_test io_fuzz_test.cpp)
crustfill_add_test(inspect_test inspect_test.cpp)
if(TARGET crustfill_cli)
  crustfill_add_test(cli_test cli_test.cpp)
  target_compile_definitions(cli_test PRIVATE CRUSTFILL_CLI="$<TARGET_FILE:crustfill_cli>")
  add_dependencies(cli_test crustfill_cli)
endif()

# --- predicates and Delaunay ---
crustfill_add_test(predicates_test predicates_test.cpp)
crustfill_add_test(delaunay3d_test delaunay3d_test.cpp)

# --- reconstruction ---
crustfill_add_test(reconstruct_test reconstruct_test.cpp)
crustfill_add_test(reconstruct_regress_test reconstruct_regress_test.cpp)
crustfill_add_test(renumber_storage_test renumber_storage_test.cpp)
crustfill_add_test(recon_holes_test recon_holes_test.cpp)

# --- hole tracing and filling ---
crustfill_add_test(intersect_test intersect_test.cpp)
crustfill_add_test(hole_fill_test hole_fill_test.cpp)

# --- command-line tool ---
