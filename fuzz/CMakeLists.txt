# libFuzzer targets (HEADFORGE_FUZZ=ON, clang only): one binary per loader, run by scripts/fuzz.sh with the seed
# corpora in fuzz/corpus/<target>/. Everything they compile is built with -fsanitize=fuzzer-no-link,address,undefined.
# Each target compiles only the sources its loader reaches (the link closure of the loader's object), not all of
# hf_framework: 15 to 21 files instead of about 100, so `--target fuzz_all` builds in minutes on 2 cores.
set(_fw ${PROJECT_SOURCE_DIR}/framework)
# (The imported OpenImageIO and OpenSSL targets live in framework/; these link the same libraries by name.)
find_package(HDF5 REQUIRED COMPONENTS C)

# The tensor core every loader returns tensors through.
add_library(hf_fuzz_tensor STATIC
  ${_fw}/core/rng.cpp ${_fw}/core/shape.cpp ${_fw}/core/storage.cpp ${_fw}/core/tensor.cpp ${_fw}/core/threads.cpp
  ${_fw}/core/unwritable.cpp ${_fw}/core/scalar_parse.cpp ${_fw}/core/strings.cpp
  ${_fw}/autograd/engine.cpp ${_fw}/autograd/grad_mode.cpp ${_fw}/autograd/node.cpp
  ${_fw}/ops/arith.cpp ${_fw}/ops/broadcast.cpp ${_fw}/ops/index.cpp ${_fw}/ops/reduce.cpp ${_fw}/ops/shape.cpp)
target_include_directories(hf_fuzz_tensor PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hf_fuzz_tensor PUBLIC EIGEN_DONT_PARALLELIZE)
target_link_libraries(hf_fuzz_tensor PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen Threads::Threads)

function(hf_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE ${HDF5_DEFINITIONS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

hf_fuzz_target(fuzz_config config_fuzz.cpp ${PROJECT_SOURCE_DIR}/experiments/stages/regression_schema.cpp
               ${_fw}/optim/adam_config.cpp ${_fw}/io/config/check.cpp ${_fw}/io/config/config.cpp
               ${_fw}/io/config/config_tree.cpp ${_fw}/io/config/dump.cpp ${_fw}/io/config/resolve.cpp
               ${_fw}/io/config/schema.cpp ${_fw}/io/config/training.cpp)
target_link_libraries(fuzz_config PRIVATE hf_fuzz_tensor yaml-cpp)

hf_fuzz_target(fuzz_mesh mesh_fuzz.cpp ${_fw}/io/mesh/mesh.cpp)
target_link_libraries(fuzz_mesh PRIVATE hf_fuzz_tensor OpenMeshCore)

hf_fuzz_target(fuzz_manifest manifest_fuzz.cpp ${PROJECT_SOURCE_DIR}/datasets/scan_set/scan_set.cpp
               ${PROJECT_SOURCE_DIR}/datasets/template/head_template.cpp ${_fw}/io/image/image.cpp
               ${_fw}/io/mesh/mesh.cpp ${_fw}/train/run_dir.cpp ${_fw}/core/sha256.cpp)
target_link_libraries(fuzz_manifest PRIVATE hf_fuzz_tensor OpenMeshCore OpenImageIO OpenImageIO_Util yaml-cpp crypto)

hf_fuzz_target(fuzz_checkpoint checkpoint_fuzz.cpp ${_fw}/io/checkpoint/checkpoint.cpp ${_fw}/io/hdf5/h5file.cpp
               ${_fw}/io/hdf5/h5_seal.cpp ${_fw}/core/sha256.cpp ${_fw}/nn/module.cpp ${_fw}/optim/optimizer.cpp)
target_link_libraries(fuzz_checkpoint PRIVATE hf_fuzz_tensor ${HDF5_C_LIBRARIES} crypto)
