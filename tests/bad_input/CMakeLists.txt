# The data-driven bad-input test (bad_input_test.cc): every tests/bad_input/*.cases file, one test per case. It
# spawns the built palpate program. The cases are listed when ctest runs (PRE_TEST), so a new or edited .cases
# file needs no rebuild.
add_executable(bad_input_tests bad_input_test.cc)
target_link_libraries(bad_input_tests PRIVATE palpate_common fmt::fmt GTest::gtest GTest::gtest_main)
target_compile_definitions(bad_input_tests PRIVATE
  PALPATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PALPATE_EXE="$<TARGET_FILE:palpate>")
add_dependencies(bad_input_tests palpate)
gtest_discover_tests(bad_input_tests DISCOVERY_MODE PRE_TEST NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
