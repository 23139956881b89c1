cmake_minimum_required(VERSION 3.22)
project(shadowvol VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the solver is numeric work and benchmarks assume optimisation.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SV_BUILD_TESTS "Build the test suite" ON)
option(SV_BUILD_BENCH "Build the benchmarks" ON)
option(SV_WITH_OCC "Build the OpenCASCADE bridge, samples and CLI (OFF: the math core and its tests only)" ON)

# Warnings, shared by every target of the project (INTERFACE target).
add_library(sv_warnings INTERFACE)
target_compile_options(sv_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

if(SV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
if(SV_WITH_OCC)
find_package(OpenCASCADE REQUIRED)
if(OpenCASCADE_VERSION VERSION_LESS 7.6 OR OpenCASCADE_VERSION VERSION_GREATER_EQUAL 7.7)
  message(WARNING "shadowvol is written against OpenCASCADE 7.6 (found ${OpenCASCADE_VERSION})")
endif()
endif()
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(shadowvol)
add_subdirectory(render)
if(SV_WITH_OCC)
  add_subdirectory(occ_bridge)
  add_subdirectory(samples)
  add_subdirectory(cli)
endif()

if(SV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SV_BUILD_BENCH AND SV_WITH_OCC)
  add_subdirectory(bench)
endif()
