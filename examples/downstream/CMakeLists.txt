# A project of its own that uses palpate only through its installed package (docs/install.md):
#   cmake --install build --prefix /opt/palpate                        (in palpate's tree)
#   cmake -S examples/downstream -B build-downstream -DCMAKE_PREFIX_PATH=/opt/palpate
#   cmake --build build-downstream && build-downstream/downstream_demo
# palpate's suite does exactly this (test install.downstream, cmake/PalpateDownstreamTest.cmake).
cmake_minimum_required(VERSION 3.22)
project(palpate_downstream LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(palpate 0.1 REQUIRED)

# Every target the package documents (docs/install.md) exists.
foreach(_t common framework primitives integrators analysis robot sensors controllers perception plant diagrams
           hardware hardware_emulated palpate)
  if(NOT TARGET palpate::${_t})
    message(FATAL_ERROR "palpate's package has no target palpate::${_t}")
  endif()
endforeach()

add_executable(downstream_demo main.cc)
# Only the folders this program uses (palpate::palpate would link all of them).
target_link_libraries(downstream_demo PRIVATE palpate::plant palpate::primitives palpate::analysis)
# The version the package says it is, to compare with the one compiled into the libraries.
target_compile_definitions(downstream_demo PRIVATE PALPATE_PACKAGE_VERSION="${palpate_VERSION}")
