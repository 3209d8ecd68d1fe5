# One Google Benchmark program per file: tests/benchmarks/<name>_benchmark.cc -> <name>_benchmark.
# Each names the libraries it needs in a comment line "// deps: a b c" at its top. A benchmark that needs MuJoCo
# (deps: mujoco, the Debian package libmujoco-dev) is skipped where MuJoCo is not installed; one that can run without
# it (deps: mujoco-optional) links it where it is installed and is compiled with PALPATE_BENCH_HAVE_MUJOCO there.
find_library(PALPATE_MUJOCO_LIBRARY mujoco)
find_path(PALPATE_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
file(GLOB _bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(_src ${_bench_srcs})
  get_filename_component(_name ${_src} NAME_WE)
  file(STRINGS ${_src} _deps_line REGEX "^// deps:" LIMIT_COUNT 1)
  string(REPLACE "// deps:" "" _deps "${_deps_line}")
  separate_arguments(_deps)
  set(_defs "")
  if("mujoco-optional" IN_LIST _deps)
    list(REMOVE_ITEM _deps mujoco-optional)
    if(PALPATE_MUJOCO_LIBRARY AND PALPATE_MUJOCO_INCLUDE_DIR)
      list(APPEND _deps ${PALPATE_MUJOCO_LIBRARY})
      set(_defs PALPATE_BENCH_HAVE_MUJOCO)
    endif()
  endif()
  if("mujoco" IN_LIST _deps)
    if(NOT PALPATE_MUJOCO_LIBRARY OR NOT PALPATE_MUJOCO_INCLUDE_DIR)
      message(STATUS "${_name}: MuJoCo (libmujoco-dev) not found, not built")
      continue()
    endif()
    list(REMOVE_ITEM _deps mujoco)
    list(APPEND _deps ${PALPATE_MUJOCO_LIBRARY})
  endif()
  add_executable(${_name} ${_src} ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cc)
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${_name} PRIVATE ${_deps} benchmark::benchmark)
  target_compile_definitions(${_name} PRIVATE PALPATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PALPATE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared" ${_defs})
endforeach()

# A smoke run of each benchmark under ctest (label "benchmark"; `ctest -L benchmark`): each program once, briefly
# (Google Benchmark's --benchmark_min_time, or its own quick options), and the test fails unless it exits 0 and
# prints its table. Timings are never asserted. Programs that run whole presses get the smallest press they take.
set(_gbench_args --benchmark_min_time=0.001)
set(_gbench_table "Benchmark +Time +CPU +Iterations")
set(palpate_smoke_controller_benchmark ${_gbench_args} ${_gbench_table})
set(palpate_smoke_framework_benchmark ${_gbench_args} ${_gbench_table})
set(palpate_smoke_integrator_benchmark ${_gbench_args} ${_gbench_table})
set(palpate_smoke_multibody_benchmark ${_gbench_args} ${_gbench_table})
set(palpate_smoke_robot_model_benchmark ${_gbench_args} ${_gbench_table})
set(palpate_smoke_sensor_benchmark ${_gbench_args} ${_gbench_table})
set(palpate_smoke_simulator_benchmark ${_gbench_args} ${_gbench_table})
set(palpate_smoke_skin_contact_benchmark ${_gbench_args} ${_gbench_table})
set(palpate_smoke_executor_benchmark 0.05 "cmp_p50.*jit_p99")
set(palpate_smoke_press_benchmark --materials aluminum --patches 200 --plants fast "material +\\| +sim s")
set(palpate_smoke_sweep_benchmark --presses 5 --press short ${_gbench_args} "sweep/5_presses/short")
set(palpate_smoke_mujoco_peer_benchmark --materials aluminum --plants fast "rt")
foreach(_src ${_bench_srcs})
  get_filename_component(_name ${_src} NAME_WE)
  if(NOT TARGET ${_name})
    continue()
  endif()
  if(NOT DEFINED palpate_smoke_${_name})
    message(FATAL_ERROR "tests/benchmarks/CMakeLists.txt: ${_name} has no smoke run (set palpate_smoke_${_name})")
  endif()
  set(_args ${palpate_smoke_${_name}})
  list(POP_BACK _args _expect)
  add_test(NAME bench.${_name}
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${_name}> "-DARGS=${_args}" "-DEXPECT=${_expect}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke.cmake)
  set_tests_properties(bench.${_name} PROPERTIES LABELS benchmark TIMEOUT 300)
endforeach()

# press_benchmark --json: the file it writes parses with the documented fields; a bad --json exits 2 before any press.
if(TARGET press_benchmark)
  set(_press_smoke --materials aluminum --patches 200 --plants fast)
  add_test(NAME bench.press_benchmark.json
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:press_benchmark> "-DARGS=${_press_smoke}"
            -DJSON=${CMAKE_CURRENT_BINARY_DIR}/press_benchmark_smoke.json -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_json.cmake)
  add_test(NAME bench.press_benchmark.json_without_file
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:press_benchmark> "-DARGS=--materials;aluminum;--json" -DEXIT=2
            "-DSAYS=--json needs a value" -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_json.cmake)
  add_test(NAME bench.press_benchmark.json_unwritable
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:press_benchmark>
            "-DARGS=--json;${CMAKE_CURRENT_BINARY_DIR}/no_such_dir/out.json" -DEXIT=2 "-DSAYS=cannot open the file"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_json.cmake)
  set_tests_properties(bench.press_benchmark.json bench.press_benchmark.json_without_file
    bench.press_benchmark.json_unwritable PROPERTIES LABELS benchmark TIMEOUT 300)
endif()
