add_executable(crustfill_cli main.cpp json_writer.cpp)
set_target_properties(crustfill_cli PROPERTIES OUTPUT_NAME crustfill)
target_link_libraries(crustfill_cli PRIVATE crustfill)
target_compile_options(crustfill_cli PRIVATE -Wall -Wextra)
