# The core compiled to WebAssembly with embind. Thin: conversions and status
# to JS errors only (bindings.cpp). One build serves the browser main thread,
# Web Workers and Node 20 (see docs/toolchain.md); a second build dir with
# CRUSTFILL_WASM_THREADS=ON gives the threaded core-mt for isolated pages.

# Link-time optimization (-flto on every object and at the link): LLVM
# optimizes the core and the bindings as one unit. And wasm-opt (binaryen 108)
# would inline every function that has a single caller, whatever its size and
# LLVM's noinline: Builder::insert (called per point) became part of
# insertRange (called per progress step). V8 (Node, Chrome) runs a function in
# its baseline compiler (Liftoff) until it is hot and never switches a running
# call to optimized code, so hot code merged into a rarely entered function
# stays unoptimized longer, and the larger function compiles longer; the
# option below keeps LLVM's inlining decisions. Both together, instructions of
# the bench's Delaunay (bench/run-delaunay.sh, same flags) under V8's default
# tiering: 100k cube -7.5%, 47k torus -5.8%, 100k sphere +1.2% (-flto alone:
# -2.9%, -2.4%, +8.3%); docs/benchmarks.md, "Session 6: the wasm Delaunay's
# tiering and code generation".
#
# Exceptions: wasm exception handling in the universal build; Emscripten's
# JS-based exceptions (-fexceptions) in the threaded one, because with
# -pthread this toolchain's wasm exception handling never selects a catch
# clause: `try { throw E{}; } catch (const E&) {}` escapes to JS as a
# WebAssembly.Exception (Emscripten 3.1.6, with and without -flto), so every
# core error of core-mt reached the page as "[object WebAssembly.Exception]"
# (docs/benchmarks.md "Browser", session 11; tests/e2e/threads.test.js).
set(CRUSTFILL_WASM_CXX_FLAGS -fwasm-exceptions -msimd128 -flto)
if(CRUSTFILL_WASM_THREADS)
  set(CRUSTFILL_WASM_CXX_FLAGS -fexceptions -msimd128 -flto)
endif()
set(CRUSTFILL_WASM_OPT_FLAGS -sBINARYEN_EXTRA_PASSES=--one-caller-inline-max-function-size=0)
set(CRUSTFILL_WASM_FLAGS
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createCore
  -sENVIRONMENT=web,worker -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB
  -sEXPORTED_FUNCTIONS=_malloc,_free ${CRUSTFILL_WASM_CXX_FLAGS} ${CRUSTFILL_WASM_OPT_FLAGS} --bind)

option(CRUSTFILL_WASM_THREADS
  "Build only the threaded module core-mt (-pthread; needs its own build dir, since every object of the core must be compiled with -pthread)" OFF)
# Threads of core-mt at most; parallel.h caps its passes at the same number.
set(CRUSTFILL_WASM_MAX_THREADS 8)

# Copy the outputs to the one path web/ imports from.
set(CRUSTFILL_WEB_WASM_DIR ${PROJECT_SOURCE_DIR}/web/src/wasm)

if(CRUSTFILL_WASM_THREADS)
  # core-mt.mjs + core-mt.wasm + core-mt.worker.js (the pthreads' worker
  # script): the same bindings with the passes of parallel.h on std::thread.
  # The pool is created with the module, before any call: a pthread can only
  # start on a worker that has loaded, and loading needs the event loop that
  # a synchronous reconstruct() holds (TOOLCHAIN.md "pthreads"). As many
  # workers as threads: the calling thread runs chunk 0 of a pass, and one
  # worker writes the run's fresh pages ahead of it (bindings.cpp
  # PageToucher). POOL_SIZE_STRICT=2
  # turns a thread beyond the pool into an error instead of a hang. Shared
  # memory can grow (to 4 GB, as the universal build); JS views of it are
  # re-fetched by the generated code (the -Wpthreads-mem-growth warning).
  set(CRUSTFILL_WASM_POOL
    "Math.max(1,Math.min(navigator.hardwareConcurrency||1,${CRUSTFILL_WASM_MAX_THREADS}))")
  target_compile_options(crustfill PRIVATE ${CRUSTFILL_WASM_CXX_FLAGS} -pthread)
  target_compile_definitions(crustfill PRIVATE CRUSTFILL_WASM_MAX_THREADS=${CRUSTFILL_WASM_MAX_THREADS})
  add_executable(core_wasm_mt bindings.cpp)
  target_link_libraries(core_wasm_mt PRIVATE crustfill)
  target_include_directories(core_wasm_mt PRIVATE ${PROJECT_SOURCE_DIR}/core/src) # parallel.h: threads()
  target_compile_options(core_wasm_mt PRIVATE ${CRUSTFILL_WASM_CXX_FLAGS} -pthread)
  target_compile_definitions(core_wasm_mt PRIVATE CRUSTFILL_WASM_MAX_THREADS=${CRUSTFILL_WASM_MAX_THREADS})
  target_link_options(core_wasm_mt PRIVATE ${CRUSTFILL_WASM_FLAGS} -pthread -Wno-pthreads-mem-growth
    "-sPTHREAD_POOL_SIZE=${CRUSTFILL_WASM_POOL}" -sPTHREAD_POOL_SIZE_STRICT=2)
  set_target_properties(core_wasm_mt PROPERTIES OUTPUT_NAME core-mt SUFFIX ".mjs")
  add_custom_command(TARGET core_wasm_mt POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CRUSTFILL_WEB_WASM_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE_DIR:core_wasm_mt>/core-mt.mjs
      $<TARGET_FILE_DIR:core_wasm_mt>/core-mt.wasm $<TARGET_FILE_DIR:core_wasm_mt>/core-mt.worker.js
      ${CRUSTFILL_WEB_WASM_DIR}/)
  return()
endif()

# The core itself is compiled with exceptions too, so a std::bad_alloc thrown
# deep in a stage unwinds its frames (destructors run) up to the binding that
# reports it; and with SIMD, which LLVM autovectorizes (TOOLCHAIN: 3x on loops).
target_compile_options(crustfill PRIVATE ${CRUSTFILL_WASM_CXX_FLAGS})

add_executable(core_wasm bindings.cpp)
target_link_libraries(core_wasm PRIVATE crustfill)
target_include_directories(core_wasm PRIVATE ${PROJECT_SOURCE_DIR}/core/src) # parallel.h: threads()
target_compile_options(core_wasm PRIVATE ${CRUSTFILL_WASM_CXX_FLAGS})
target_link_options(core_wasm PRIVATE ${CRUSTFILL_WASM_FLAGS})
set_target_properties(core_wasm PROPERTIES OUTPUT_NAME core SUFFIX ".mjs")

# The same module with the wasm embedded, for the single-file page that works
# from file:// (TOOLCHAIN: SINGLE_FILE + inline iife worker).
add_executable(core_wasm_single bindings.cpp)
target_link_libraries(core_wasm_single PRIVATE crustfill)
target_include_directories(core_wasm_single PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_compile_options(core_wasm_single PRIVATE ${CRUSTFILL_WASM_CXX_FLAGS})
target_link_options(core_wasm_single PRIVATE ${CRUSTFILL_WASM_FLAGS} -sSINGLE_FILE=1)
set_target_properties(core_wasm_single PROPERTIES OUTPUT_NAME core-single SUFFIX ".mjs")
add_custom_command(TARGET core_wasm POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CRUSTFILL_WEB_WASM_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE_DIR:core_wasm>/core.mjs $<TARGET_FILE_DIR:core_wasm>/core.wasm ${CRUSTFILL_WEB_WASM_DIR}/)
add_custom_command(TARGET core_wasm_single POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CRUSTFILL_WEB_WASM_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE_DIR:core_wasm_single>/core-single.mjs ${CRUSTFILL_WEB_WASM_DIR}/)
