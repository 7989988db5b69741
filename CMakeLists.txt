cmake_minimum_required(VERSION 3.20)
project(headforge VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=native -DNDEBUG")

option(HEADFORGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The CI sanitizer subset (tests/CMakeLists.txt) compiles at -O1 with line tables only: a third less compile time,
# stack traces still name the line. (Set here: a -D of this variable would be shadowed by the set below.)
if(HEADFORGE_SANITIZE AND HEADFORGE_TEST_SUBSET)
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -march=native -DNDEBUG")
else()
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -march=native -DNDEBUG")
endif()
if(HEADFORGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets (fuzz/, scripts/fuzz.sh): configure a separate build folder with clang, e.g.
#   CXX=clang++ CC=clang cmake -S . -B build-fuzz -DHEADFORGE_FUZZ=ON && cmake --build build-fuzz --target fuzz_all
option(HEADFORGE_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; instruments everything they link)" OFF)
if(HEADFORGE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HEADFORGE_FUZZ needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# GCC 12's SLP vectoriser miscompiles passing small structs of constants by value under -march=native (AVX-512):
# a default Conv2dGeometry{} arrived with pad_h = 1. Loop vectorisation stays on.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-tree-slp-vectorize)
endif()

# Where tests look for ../shared (overridable at run time with HEADFORGE_SHARED).
set(HEADFORGE_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(framework)
add_subdirectory(datasets)
add_subdirectory(render)
add_subdirectory(losses)
add_subdirectory(models)
add_subdirectory(eval)
add_subdirectory(experiments)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
if(HEADFORGE_FUZZ)
  add_subdirectory(fuzz)
  add_custom_target(fuzz_all DEPENDS fuzz_config fuzz_manifest fuzz_mesh fuzz_checkpoint)
endif()
