cmake_minimum_required(VERSION 3.25)
project(roverloop VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ROVERLOOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROVERLOOP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ROVERLOOP_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(ROVERLOOP_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; see scripts/fuzz)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Warnings on and clean, for our own targets only.
add_library(roverloop_warnings INTERFACE)
target_compile_options(roverloop_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)

if(ROVERLOOP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Fuzzing: every library is instrumented for libFuzzer's coverage (fuzzer-no-link) and
# checked by ASan + UBSan; only the fuzz/ executables link libFuzzer's main.
if(ROVERLOOP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ROVERLOOP_FUZZ=ON needs clang (libFuzzer), but the C++ compiler is "
      "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}: configure a new build folder with "
      "CC=clang CXX=clang++ (Debian: apt-get install clang-14 libclang-rt-14-dev), or use scripts/fuzz")
  endif()
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS -fsanitize=fuzzer)
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }
  ]] ROVERLOOP_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(NOT ROVERLOOP_HAVE_LIBFUZZER)
    message(FATAL_ERROR "ROVERLOOP_FUZZ=ON: ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer: "
      "install libFuzzer's runtime (Debian 12: apt-get install libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the public benchmark instances live (../shared/benchmarks next to the checkout).
set(ROVERLOOP_BENCHMARKS_DIR "${CMAKE_SOURCE_DIR}/../shared/benchmarks" CACHE PATH
  "Folder of public benchmark instances (shared/benchmarks)")
get_filename_component(ROVERLOOP_BENCHMARKS_DIR "${ROVERLOOP_BENCHMARKS_DIR}" ABSOLUTE)

add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(agents)
add_subdirectory(world)
add_subdirectory(coordinator)
add_subdirectory(cli)
if(ROVERLOOP_FUZZ)
  add_subdirectory(fuzz)
endif()

if(ROVERLOOP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(ROVERLOOP_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(benchmarks)
  else()
    message(STATUS "Google Benchmark not found: micro-benchmarks are not built")
  endif()
endif()
