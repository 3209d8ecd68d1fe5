# One Google Benchmark program per file: tests/benchmarks/<name>_benchmark.cc -> <name>_benchmark.
# Each names the libraries it needs in a comment line "// deps: a b c" at its top.
file(GLOB _bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(_src ${_bench_srcs})
  get_filename_component(_name ${_src} NAME_WE)
  file(STRINGS ${_src} _deps_line REGEX "^// deps:" LIMIT_COUNT 1)
  string(REPLACE "// deps:" "" _deps "${_deps_line}")
  separate_arguments(_deps)
  add_executable(${_name} ${_src} ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cc)
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${_name} PRIVATE ${_deps} benchmark::benchmark)
  target_compile_definitions(${_name} PRIVATE PALPATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PALPATE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endforeach()
