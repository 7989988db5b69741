# One test binary (headforge-tests) holding every *_test.cpp; each GoogleTest case is a CTest test.
include(GoogleTest)
file(GLOB_RECURSE HF_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB HF_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(headforge-tests ${HF_TEST_SOURCES} ${HF_TEST_SUPPORT})
target_link_libraries(headforge-tests PRIVATE hf_stages hf_framework GTest::gtest GTest::gtest_main)
# CLI tests run build/headforge as a subprocess.
add_dependencies(headforge-tests headforge)
target_include_directories(headforge-tests PRIVATE ${PROJECT_SOURCE_DIR})
# The bad-input corpus spoils HDF5 files (drops a group, rewrites an attribute) with HDF5's C API.
find_package(HDF5 REQUIRED COMPONENTS C)
target_include_directories(headforge-tests PRIVATE ${HDF5_INCLUDE_DIRS})
# Only support/source_root.cpp sees the checkout path, so the other files compile the same in any checkout.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/support/source_root.cpp PROPERTIES
                            COMPILE_DEFINITIONS HEADFORGE_SOURCE_ROOT="${HEADFORGE_SOURCE_ROOT}")
set_target_properties(headforge-tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
gtest_discover_tests(headforge-tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
