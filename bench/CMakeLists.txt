# headforge-bench: Google Benchmark cases, run side by side with ../shared/bench/torch_ref.
file(GLOB HF_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(headforge-bench ${HF_BENCH_SOURCES})
target_include_directories(headforge-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(headforge-bench PRIVATE hf_render hf_models hf_losses hf_framework benchmark::benchmark benchmark::benchmark_main)
set_target_properties(headforge-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# headforge-superres-bench: `maps upscale`'s network on the first N tiles, beside bench/superres_torch.py --max-tiles
add_executable(headforge-superres-bench ${CMAKE_CURRENT_SOURCE_DIR}/superres/upscale_tiles.cpp)
target_include_directories(headforge-superres-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(headforge-superres-bench PRIVATE hf_models hf_framework CLI11::CLI11)
set_target_properties(headforge-superres-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
