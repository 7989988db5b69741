# The paper's figures and metrics (eval/), each computed from a trained model; used by `headforge eval`.
file(GLOB_RECURSE HF_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hf_eval STATIC ${HF_EVAL_SOURCES})
# Ceres: the HSV baseline's offset fit (hsv_baseline.cpp, spec §9.3)
find_package(Ceres REQUIRED)
target_link_libraries(hf_eval PUBLIC hf_models hf_datasets hf_framework PRIVATE Ceres::ceres)
