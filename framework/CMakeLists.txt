# The engine: tensors, autograd, ops, nn, optim (and later io, train). Depends on nothing above it.
file(GLOB_RECURSE HF_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# oneDNN (Debian libdnnl-dev 2.x, built with OpenMP, so it runs on our pool): the fast convolution kernels.
find_package(dnnl CONFIG REQUIRED)
add_library(hf_framework STATIC ${HF_FRAMEWORK_SOURCES})
target_include_directories(hf_framework PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hf_framework PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen Threads::Threads DNNL::dnnl)
# Eigen's GEMM must not spawn its own threads inside our OpenMP regions; we parallelise around it.
target_compile_definitions(hf_framework PUBLIC EIGEN_DONT_PARALLELIZE)
# Image I/O (framework/io/image) through OpenImageIO; mesh I/O (framework/io/mesh) through OpenMesh.
find_package(OpenImageIO CONFIG REQUIRED)
# Debian's OIIO 2.4 export names /usr/include/opencv4 (its OpenCV plugin) even when OpenCV is not installed; CMake
# refuses imported targets with missing include dirs, so keep only the folders that exist.
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
  if(_dirs)
    set(_kept "")
    foreach(_d IN LISTS _dirs)
      if(EXISTS "${_d}")
        list(APPEND _kept "${_d}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_kept}")
  endif()
endforeach()
find_package(OpenMesh CONFIG REQUIRED)
target_link_libraries(hf_framework PUBLIC OpenImageIO::OpenImageIO OpenMeshCore)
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
# .npz archives (framework/io/npy: pytorch-fid's statistics files) through libzip, found by pkg-config: Debian's
# libzip-dev CMake config names /usr/bin/zipcmp and friends, which live in packages it does not depend on.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
target_link_libraries(hf_framework PUBLIC PkgConfig::LIBZIP)
# The run directory records the git revision of this source tree.
# Only run_dir.cpp sees the checkout path, so the other files compile the same in any checkout (ccache hits).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/train/run_dir.cpp PROPERTIES
                            COMPILE_DEFINITIONS HEADFORGE_SOURCE_ROOT="${HEADFORGE_SOURCE_ROOT}")
