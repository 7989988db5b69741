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
# Checkpoints (HDF5's C API), their parameter hashes (OpenSSL's libcrypto) and run statistics (nlohmann-json).
# FindHDF5 probes its C wrapper with the C compiler.
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenSSL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
target_include_directories(hf_framework PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(hf_framework PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(hf_framework PUBLIC ${HDF5_C_LIBRARIES} OpenSSL::Crypto nlohmann_json::nlohmann_json)
# The run directory records the git revision of this source tree.
target_compile_definitions(hf_framework PRIVATE HEADFORGE_SOURCE_ROOT="${HEADFORGE_SOURCE_ROOT}")
