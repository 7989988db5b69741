# One test binary (headforge-tests) holding every *_test.cpp; each GoogleTest case is a CTest test.
include(GoogleTest)
file(GLOB_RECURSE HF_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# HEADFORGE_TEST_SUBSET: only the library tests of parsing, I/O, checkpoints, the trainer and the engine, which .ci/run
# builds and runs under AddressSanitizer + UndefinedBehaviorSanitizer (scripts/test.sh --sanitize-subset). They link
# hf_framework and hf_datasets alone: no CLI test (those run build/headforge, which links every model and stage) and
# no config test (it registers the stages), so the models, stages and CLI are not compiled; that halves the build.
option(HEADFORGE_TEST_SUBSET "Build only the sanitizer subset of the tests" OFF)
if(HEADFORGE_TEST_SUBSET)
  file(GLOB HF_TEST_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/autograd/*_test.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/io/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/train/*_test.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/optim/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/nn/*_test.cpp)
  # config_test and stage_registry_test need the registered stages (hf_stages), which the subset does not build.
  list(REMOVE_ITEM HF_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/io/config_test.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/train/stage_registry_test.cpp)
  foreach(_t ops/elementwise ops/reduce ops/matmul ops/shape ops/conv datasets/scan_set)
    list(APPEND HF_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${_t}_test.cpp)
  endforeach()
endif()
file(GLOB HF_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
if(HEADFORGE_TEST_SUBSET)
  list(REMOVE_ITEM HF_TEST_SUPPORT ${CMAKE_CURRENT_SOURCE_DIR}/support/quick_pipeline.cpp)  # trains a pipeline
endif()
add_executable(headforge-tests ${HF_TEST_SOURCES} ${HF_TEST_SUPPORT})
if(HEADFORGE_TEST_SUBSET)
  target_link_libraries(headforge-tests PRIVATE hf_datasets hf_framework GTest::gtest GTest::gtest_main)
else()
  target_link_libraries(headforge-tests PRIVATE hf_stages hf_eval hf_framework GTest::gtest GTest::gtest_main)
  # CLI tests run build/headforge as a subprocess.
  add_dependencies(headforge-tests headforge)
endif()
target_include_directories(headforge-tests PRIVATE ${PROJECT_SOURCE_DIR})
# The bad-input corpus spoils HDF5 files (drops a group, rewrites an attribute) with HDF5's C API.
find_package(HDF5 REQUIRED COMPONENTS C)
target_include_directories(headforge-tests PRIVATE ${HDF5_INCLUDE_DIRS})
# The export tests read the .glb back with tinygltf.
find_package(TinyGLTF REQUIRED)
target_link_libraries(headforge-tests PRIVATE TinyGLTF::TinyGLTF)
# Only support/source_root.cpp sees the checkout path, so the other files compile the same in any checkout.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/support/source_root.cpp PROPERTIES
                            COMPILE_DEFINITIONS HEADFORGE_SOURCE_ROOT="${HEADFORGE_SOURCE_ROOT}")
set_target_properties(headforge-tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The fault-injection script's short run: 5 random SIGKILLs, 2 during checkpoint writes, a full disk and a read-only
# folder (tmpfs mounts; skipped, saying so, where mounting is not allowed). The 100-kill run is the script's default.
if(NOT HEADFORGE_TEST_SUBSET)  # it runs build/headforge
add_test(NAME faults.short COMMAND bash ${PROJECT_SOURCE_DIR}/tests/faults/run_faults.sh --kills 5 --write-kills 2
         --build ${CMAKE_BINARY_DIR})
set_tests_properties(faults.short PROPERTIES ENVIRONMENT
                     "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp" TIMEOUT 600)
endif()
gtest_discover_tests(headforge-tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
