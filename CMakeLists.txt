# palpate: a Drake-style systems framework and the tactile exploration system of Su et al. (2012).
cmake_minimum_required(VERSION 3.22)
project(palpate VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PALPATE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PALPATE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Build only the libFuzzer targets of tests/fuzz (clang, a build folder of their own; ./dev.sh fuzz).
option(PALPATE_FUZZ "Build only the fuzz targets (tests/fuzz)" OFF)
if(PALPATE_FUZZ)
  set(PALPATE_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(PALPATE_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PalpateDependencies)   # find_package for everything, and the Simbody/SUNDIALS traps handled once
include(PalpateTargets)        # palpate_add_library / palpate_add_test helpers
include(PalpateSanitizers)     # PALPATE_SANITIZE: the whole build under ASan+UBSan or TSan

if(PALPATE_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)
# PALPATE_WERROR (CI turns it on: dev.sh with CI=true): the project's own code also under -Wpedantic, and every warning
# an error. Dependencies' headers are included as SYSTEM (imported targets, palpate::simbody), so their warnings stay
# theirs.
option(PALPATE_WERROR "Compile palpate's own code with -Wall -Wextra -Wpedantic -Werror" OFF)
if(PALPATE_WERROR)
  add_compile_options(-Wpedantic -Werror)
  # GCC 12 at -O3 reports -Wstringop-overflow inside fmt 9's fill_t::operator= (fmt/core.h) wherever it inlines
  # fmt's parsing of format specs: a false positive in fmt's code, which stays a warning here and does not stop the
  # build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
     AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-error=stringop-overflow)
  endif()
endif()

# One library per folder of the design card (systems/ has one per sub-folder).
add_subdirectory(systems)
add_subdirectory(plant)
add_subdirectory(hardware)
add_subdirectory(diagrams)
add_subdirectory(examples)
add_subdirectory(viewer)       # the page of `palpate view` (three.js from npm, bundled)
include(PalpateInstall)        # install rules and the palpateConfig.cmake package (docs/install.md)

if(PALPATE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
