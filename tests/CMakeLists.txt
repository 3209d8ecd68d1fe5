include(GoogleTest)
# Test support: a global allocation counter (operator new replaced) and paths. An OBJECT library, so every test
# program gets the replacement operator new linked in.
add_library(palpate_test_support OBJECT support/alloc_counter.cc)
target_include_directories(palpate_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(palpate_test_support PUBLIC GTest::gtest)

palpate_add_test(DIR common DEPS palpate_common)
# version_test compares the built version with the top CMakeLists.txt's project(VERSION).
target_compile_definitions(common_tests PRIVATE PALPATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
palpate_add_test(DIR framework DEPS palpate_framework palpate_primitives)
palpate_add_test(DIR primitives DEPS palpate_primitives)
palpate_add_test(DIR analysis/integrators DEPS palpate_integrators palpate::simbody)
palpate_add_test(DIR analysis DEPS palpate_analysis palpate_primitives palpate::simbody)
palpate_add_test(DIR robot DEPS palpate_robot palpate_plant palpate_diagrams orocos-kdl)
palpate_add_test(DIR sensors DEPS palpate_sensors palpate_analysis palpate_primitives)
palpate_add_test(DIR controllers DEPS palpate_controllers palpate_primitives palpate_analysis)
palpate_add_test(DIR perception DEPS palpate_perception)
palpate_add_test(DIR plant DEPS palpate_plant palpate_analysis palpate_primitives orocos-kdl)
palpate_add_test(DIR hardware DEPS palpate_hardware palpate_hardware_emulated)
palpate_add_test(DIR diagrams DEPS palpate_diagrams)
palpate_add_test(DIR integration DEPS palpate_diagrams palpate_hardware palpate_hardware_emulated)
# bridge_process_test spawns the built `palpate` binary (`palpate emulator` and `palpate deploy` as two processes).
target_compile_definitions(integration_tests PRIVATE PALPATE_EXE="$<TARGET_FILE:palpate>")
add_dependencies(integration_tests palpate)
# The Slurm job array of examples/slurm/ on a one-node cluster of its own (munge, slurmctld, slurmd; root): skipped,
# saying why, where Slurm cannot start, a failure in CI (CI=true).
add_test(NAME integration.slurm_cluster
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/slurm_cluster_test.sh $<TARGET_FILE:palpate> ${PROJECT_SOURCE_DIR})
set_tests_properties(integration.slurm_cluster PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
# The viewer's page in a real browser (tests/viewer/CMakeLists.txt).
add_subdirectory(viewer)
# The bad-input cases (tests/bad_input/*.cases) run the built `palpate` binary.
add_subdirectory(bad_input)

# The worked example runs as a test: it checks its own result and exits non-zero if it is wrong.
add_test(NAME examples.custom_diagram
  COMMAND custom_diagram ${CMAKE_CURRENT_BINARY_DIR}/custom_diagram.csv)
set_tests_properties(examples.custom_diagram PROPERTIES TIMEOUT 300)
# The README's "Composing a diagram" is examples/readme_snippet.cc's [readme] region (docs.readme_snippet), and
# that program runs a press and checks it reached its hold at the target force.
add_test(NAME examples.readme_snippet COMMAND readme_snippet)
set_tests_properties(examples.readme_snippet PROPERTIES TIMEOUT 300)
add_test(NAME docs.readme_snippet
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/PalpateCheckReadmeSnippet.cmake)
# `palpate --version`: the project's version and a commit of this checkout (or "unknown"), exit 0.
add_test(NAME examples.palpate_version
  COMMAND ${CMAKE_COMMAND} -DPALPATE=$<TARGET_FILE:palpate> -DVERSION=${PROJECT_VERSION}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/PalpateCheckVersion.cmake)
# The installed package, used by a project of its own (examples/downstream): install into a temporary prefix,
# configure and build the project against it alone, run it (cmake/PalpateDownstreamTest.cmake). Not in a sanitizer
# build: its libraries need the sanitizers' runtime, which a user's project does not link.
if(NOT PALPATE_SANITIZE)
  add_test(NAME install.downstream
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
            -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
            -DCOMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
            -P ${PROJECT_SOURCE_DIR}/cmake/PalpateDownstreamTest.cmake)
  # It compiles a small project (about a minute on two cores) and runs two short simulations.
  set_tests_properties(install.downstream PROPERTIES TIMEOUT 900 PROCESSORS 2)
endif()

# Every library source file has its mirrored test (docs/conventions.md, "Tests mirror the sources").
add_test(NAME lint.test_layout
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/PalpateCheckLayout.cmake)
set_tests_properties(lint.test_layout PROPERTIES LABELS lint)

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
