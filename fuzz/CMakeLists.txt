# The scene-input fuzz target (-DQFLOW_FUZZ=ON with clang; scripts/fuzz.sh builds and runs it).
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE qflow_compare)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
