# The headforge CLI: one file per verb under experiments/cli/.
file(GLOB HF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(headforge ${HF_CLI_SOURCES})
target_link_libraries(headforge PRIVATE hf_framework CLI11::CLI11)
set_target_properties(headforge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
