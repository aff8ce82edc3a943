# The core compiled to WebAssembly with embind. Thin: conversions and status
# to JS errors only (bindings.cpp). One build serves the browser main thread,
# Web Workers and Node 20 (see docs/toolchain.md).
set(CRUSTFILL_WASM_FLAGS
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createCore
  -sENVIRONMENT=web,worker -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB
  -sEXPORTED_FUNCTIONS=_malloc,_free -fexceptions -msimd128 --bind)

# The core itself is compiled with exceptions too, so a std::bad_alloc thrown
# deep in a stage unwinds its frames (destructors run) up to the binding that
# reports it; and with SIMD, which LLVM autovectorizes (TOOLCHAIN: 3x on loops).
target_compile_options(crustfill PRIVATE -fexceptions -msimd128)

add_executable(core_wasm bindings.cpp)
target_link_libraries(core_wasm PRIVATE crustfill)
target_compile_options(core_wasm PRIVATE -fexceptions -msimd128)
target_link_options(core_wasm PRIVATE ${CRUSTFILL_WASM_FLAGS})
set_target_properties(core_wasm PROPERTIES OUTPUT_NAME core SUFFIX ".mjs")

# The same module with the wasm embedded, for the single-file page that works
# from file:// (TOOLCHAIN: SINGLE_FILE + inline iife worker).
add_executable(core_wasm_single bindings.cpp)
target_link_libraries(core_wasm_single PRIVATE crustfill)
target_compile_options(core_wasm_single PRIVATE -fexceptions -msimd128)
target_link_options(core_wasm_single PRIVATE ${CRUSTFILL_WASM_FLAGS} -sSINGLE_FILE=1)
set_target_properties(core_wasm_single PROPERTIES OUTPUT_NAME core-single SUFFIX ".mjs")

# Copy the outputs to the one path web/ imports from.
set(CRUSTFILL_WEB_WASM_DIR ${PROJECT_SOURCE_DIR}/web/src/wasm)
add_custom_command(TARGET core_wasm POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CRUSTFILL_WEB_WASM_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE_DIR:core_wasm>/core.mjs $<TARGET_FILE_DIR:core_wasm>/core.wasm ${CRUSTFILL_WEB_WASM_DIR}/)
add_custom_command(TARGET core_wasm_single POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CRUSTFILL_WEB_WASM_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE_DIR:core_wasm_single>/core-single.mjs ${CRUSTFILL_WEB_WASM_DIR}/)
