# Scan sets, the synthetic scan generator, templates, preparation into HDF5 (datasets/). Built on framework/ only.
file(GLOB_RECURSE HF_DATASETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hf_datasets STATIC ${HF_DATASETS_SOURCES})
target_link_libraries(hf_datasets PUBLIC hf_framework)
