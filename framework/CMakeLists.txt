# The engine: tensors, autograd, ops, nn, optim (and later io, train). Depends on nothing above it.
file(GLOB_RECURSE HF_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hf_framework STATIC ${HF_FRAMEWORK_SOURCES})
target_include_directories(hf_framework PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hf_framework PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen Threads::Threads)
# Eigen's GEMM must not spawn its own threads inside our OpenMP regions; we parallelise around it.
target_compile_definitions(hf_framework PUBLIC EIGEN_DONT_PARALLELIZE)
# io/config: layered YAML configs with schemas.
find_package(yaml-cpp REQUIRED)
target_link_libraries(hf_framework PUBLIC yaml-cpp)
