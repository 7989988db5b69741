# libFuzzer targets (HEADFORGE_FUZZ=ON, clang only): one binary per loader, run by scripts/fuzz.sh with the seed
# corpora in fuzz/corpus/<target>/. Everything they link is built with -fsanitize=fuzzer-no-link,address,undefined.
function(hf_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

hf_fuzz_target(fuzz_config config_fuzz.cpp ${PROJECT_SOURCE_DIR}/experiments/stages/regression_schema.cpp)
target_link_libraries(fuzz_config PRIVATE hf_framework)
hf_fuzz_target(fuzz_manifest manifest_fuzz.cpp)
target_link_libraries(fuzz_manifest PRIVATE hf_datasets hf_framework)
hf_fuzz_target(fuzz_mesh mesh_fuzz.cpp)
target_link_libraries(fuzz_mesh PRIVATE hf_framework)
hf_fuzz_target(fuzz_checkpoint checkpoint_fuzz.cpp)
target_link_libraries(fuzz_checkpoint PRIVATE hf_framework)
