cmake_minimum_required(VERSION 3.22)
project(zeta VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Debian ships FindOpenVDB.cmake under the system cmake folder, not as a config package.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB)

include(GNUInstallDirs)

find_package(OpenVDB REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(Imath REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# tools/test.sh --sanitize: every target built with the sanitizers named (address,undefined or
# thread); any report fails the test that triggered it. The Python module and the install test
# are left out (they would need the sanitizer runtime preloaded into python and the consumer).
set(ZETA_SANITIZE "" CACHE STRING "Sanitizers: address,undefined or thread (empty: none)")
# tools/fuzz.sh: the libFuzzer harnesses too, every target instrumented for coverage (clang).
# tools/test.sh --sanitize address,undefined turns it on as well, so that CI's suite and its
# fuzzers share one build.
option(ZETA_FUZZ "Build the libFuzzer harnesses (needs clang; implies address,undefined)" OFF)
if(ZETA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ZETA_FUZZ needs clang (CXX=clang++-14)")
  endif()
  if(NOT ZETA_SANITIZE)
    set(ZETA_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(ZETA_SANITIZE)
  add_compile_options(-fsanitize=${ZETA_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # Line tables are all a report's stack needs; full debug information doubles the build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options(-gline-tables-only -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/tools/ubsan_ignorelist.txt)
  else()
    add_compile_options(-g1)
  endif()
  add_link_options(-fsanitize=${ZETA_SANITIZE})
  # ASan and UBSan at -O1, as their and libFuzzer's documentation build: the checks bound the
  # run's speed, and -O2's inlining took a quarter more of the build (a kernel file: 122 s of
  # CPU at -O2, 94 s at -O1). Not TSan: it checks every memory access, and -O1 leaves more of
  # them (its threaded suite: 270 s at -O1, 213 s at -O2; a determinism test 82 s against
  # 20 s). Added last, -O1 overrides the build type's level.
  if(NOT ZETA_SANITIZE STREQUAL "thread")
    add_compile_options(-O1)
  endif()
endif()
# How many times longer the tests' time bounds (hang checks, ctest's timeouts) are: the
# sanitizers' checks make everything several times slower, TSan's most.
set(ZETA_TIME_SCALE 1)
if(ZETA_SANITIZE STREQUAL "thread")
  set(ZETA_TIME_SCALE 10)
elseif(ZETA_SANITIZE)
  set(ZETA_TIME_SCALE 4)
endif()

# Precompiled headers: OpenVDB's and TBB's headers take most of a translation unit's parse
# (about 5 s of CPU for <openvdb/openvdb.h> alone, and nearly every file includes it), so each
# large target compiles them once. ZETA_PCH=OFF compiles without them.
option(ZETA_PCH "Precompile the OpenVDB, TBB (and GoogleTest) headers" ON)
function(zeta_precompile target)
  if(ZETA_PCH)
    target_precompile_headers(${target} PRIVATE <openvdb/openvdb.h> ${ARGN})
  endif()
endfunction()

# Unity builds: each target's files are compiled in batches, so the headers and templates
# they share (CLI11, GoogleTest, OpenVDB's) are parsed and instantiated once a batch, not once
# a file. The kernels stay files of their own (src/CMakeLists.txt): each is large alone, and
# apart they compile in parallel. ZETA_UNITY=OFF rebuilds one file at a time while developing.
option(ZETA_UNITY "Compile each target's files in batches (a unity build)" ON)
set(CMAKE_UNITY_BUILD ${ZETA_UNITY})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

add_subdirectory(src)
if(NOT ZETA_SANITIZE AND NOT ZETA_FUZZ)
  add_subdirectory(python)
endif()

# Google Benchmark (Debian's libbenchmark-dev) is optional: without it there are no micro-benchmarks.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench/micro)
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
