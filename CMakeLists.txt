cmake_minimum_required(VERSION 3.16)
project(smf VERSION 0.1.0 LANGUAGES CXX)

# Tests, examples, benchmarks and install are on only when smf is the top-level project
# (so add_subdirectory / FetchContent users get just the target).
set(SMF_MAIN_PROJECT OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(SMF_MAIN_PROJECT ON)
endif()

option(SMF_BUILD_TESTS "Build the doctest suites" ${SMF_MAIN_PROJECT})
option(SMF_BUILD_EXAMPLES "Build the example programs" ${SMF_MAIN_PROJECT})
option(SMF_BUILD_BENCHMARKS "Build the benchmarks" ${SMF_MAIN_PROJECT})
option(SMF_INSTALL "Generate the install target" ${SMF_MAIN_PROJECT})
option(SMF_USE_OPENMP "Parallel loops and Eigen GEMM through OpenMP" ON)
option(SMF_USE_CHOLMOD "Use SuiteSparse CHOLMOD for the Poisson factorization when found" ON)
option(SMF_USE_ASSIMP "Read rigged assets (FBX, glTF, ...) through assimp when found" ON)
option(SMF_NATIVE "Compile the project's own programs with -march=native" ${SMF_MAIN_PROJECT})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES AND SMF_MAIN_PROJECT)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(smfDependencies)

add_library(smf INTERFACE)
add_library(smf::smf ALIAS smf)
target_compile_features(smf INTERFACE cxx_std_17)
target_include_directories(smf INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
smf_link_dependencies(smf)

if(SMF_BUILD_TESTS OR SMF_BUILD_EXAMPLES OR SMF_BUILD_BENCHMARKS)
  add_library(smf_project_options INTERFACE)
  target_compile_options(smf_project_options INTERFACE -Wall -Wextra -Wno-unused-parameter -Wno-maybe-uninitialized)
  if(SMF_NATIVE)
    target_compile_options(smf_project_options INTERFACE -march=native)
  endif()
endif()

if(SMF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SMF_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SMF_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SMF_INSTALL)
  include(smfInstall)
endif()
