include(GoogleTest)
# Test support: a global allocation counter (operator new replaced) and paths. An OBJECT library, so every test
# program gets the replacement operator new linked in.
add_library(palpate_test_support OBJECT support/alloc_counter.cc)
target_include_directories(palpate_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(palpate_test_support PUBLIC GTest::gtest)

palpate_add_test(DIR common DEPS palpate_common)
palpate_add_test(DIR framework DEPS palpate_framework palpate_primitives)
palpate_add_test(DIR primitives DEPS palpate_primitives)
palpate_add_test(DIR analysis/integrators DEPS palpate_integrators palpate::simbody)
palpate_add_test(DIR analysis DEPS palpate_analysis palpate_primitives palpate::simbody)
palpate_add_test(DIR robot DEPS palpate_robot palpate_plant palpate_diagrams orocos-kdl)
palpate_add_test(DIR sensors DEPS palpate_sensors palpate_analysis palpate_primitives)
palpate_add_test(DIR controllers DEPS palpate_controllers palpate_primitives palpate_analysis)
palpate_add_test(DIR perception DEPS palpate_perception)
palpate_add_test(DIR plant DEPS palpate_plant palpate_analysis orocos-kdl)
palpate_add_test(DIR hardware DEPS palpate_hardware palpate_hardware_emulated)
palpate_add_test(DIR diagrams DEPS palpate_diagrams)
palpate_add_test(DIR integration DEPS palpate_diagrams palpate_hardware palpate_hardware_emulated)
# bridge_process_test spawns the built `palpate` binary (`palpate emulator` and `palpate deploy` as two processes).
target_compile_definitions(integration_tests PRIVATE PALPATE_EXE="$<TARGET_FILE:palpate>")
add_dependencies(integration_tests palpate)
# The viewer's page in a real browser (tests/viewer/CMakeLists.txt).
add_subdirectory(viewer)
# The bad-input cases (tests/bad_input/*.cases) run the built `palpate` binary.
add_subdirectory(bad_input)

# The worked example runs as a test: it checks its own result and exits non-zero if it is wrong.
add_test(NAME examples.custom_diagram
  COMMAND custom_diagram ${CMAKE_CURRENT_BINARY_DIR}/custom_diagram.csv)
set_tests_properties(examples.custom_diagram PROPERTIES TIMEOUT 300)

# The sources match .clang-format. clang-format 14 (Debian 12's, which dev.sh installs) defines the layout; another
# version formats some constructs differently, so the check is registered only with 14. In CI its absence is an error.
find_program(PALPATE_CLANG_FORMAT NAMES clang-format-14 clang-format)
set(palpate_clang_format_ok FALSE)
if(PALPATE_CLANG_FORMAT)
  execute_process(COMMAND "${PALPATE_CLANG_FORMAT}" --version OUTPUT_VARIABLE palpate_cf_version)
  if(palpate_cf_version MATCHES "version 14\\.")
    set(palpate_clang_format_ok TRUE)
  endif()
endif()
if(palpate_clang_format_ok)
  add_test(NAME lint.clang_format
    COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${PALPATE_CLANG_FORMAT} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -P ${PROJECT_SOURCE_DIR}/cmake/PalpateCheckFormat.cmake)
elseif(DEFINED ENV{CI})
  message(FATAL_ERROR "CI: clang-format 14 is needed for the format check (found: '${PALPATE_CLANG_FORMAT}')")
else()
  message(STATUS "palpate: no clang-format 14, the format check (lint.clang_format) is not registered")
endif()

if(PALPATE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
