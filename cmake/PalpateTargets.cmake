include(GNUInstallDirs)

# palpate_add_library(NAME <target> DIR <folder> [SHARED] [DEPS ...])
#   One library of all *.cc in <folder> (not recursive), includes rooted at the project's top. It is also
#   palpate::<name without palpate_> (as in the installed package), installed with its folder's headers under
#   include/palpate/<folder>/ (so "systems/framework/leaf_system.h" resolves against include/palpate), and exported
#   in palpateTargets (cmake/PalpateInstall.cmake, docs/install.md).
function(palpate_add_library)
  cmake_parse_arguments(ARG "SHARED" "NAME;DIR" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${ARG_DIR}/*.cc)
  if(ARG_SHARED AND _srcs)
    add_library(${ARG_NAME} SHARED ${_srcs})
  elseif(_srcs)
    add_library(${ARG_NAME} STATIC ${_srcs})
  else()
    add_library(${ARG_NAME} INTERFACE)
  endif()
  set(_includes $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/palpate>)
  get_target_property(_type ${ARG_NAME} TYPE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${ARG_NAME} INTERFACE ${_includes})
    target_link_libraries(${ARG_NAME} INTERFACE ${ARG_DEPS})
  else()
    target_include_directories(${ARG_NAME} PUBLIC ${_includes})
    target_link_libraries(${ARG_NAME} PUBLIC ${ARG_DEPS})
  endif()
  string(REGEX REPLACE "^palpate_" "" _export_name ${ARG_NAME})
  set_target_properties(${ARG_NAME} PROPERTIES EXPORT_NAME ${_export_name})
  add_library(palpate::${_export_name} ALIAS ${ARG_NAME})
  install(TARGETS ${ARG_NAME} EXPORT palpateTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  file(GLOB _headers CONFIGURE_DEPENDS ${ARG_DIR}/*.h)
  get_filename_component(_dir ${ARG_DIR} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  file(RELATIVE_PATH _folder ${PROJECT_SOURCE_DIR} ${_dir})
  install(FILES ${_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/palpate/${_folder})
  set_property(GLOBAL APPEND PROPERTY PALPATE_LIBRARIES ${ARG_NAME})
endfunction()

# palpate_add_test(DIR <tests/sub-folder> DEPS ...)
#   One GoogleTest program per test folder (tests/<dir>/*_test.cc), registered with CTest test by test. A folder
#   without tests is an error: a registration that builds nothing would pass unnoticed. Each build tree gives its
#   tests a temporary folder of its own (TEST_TMPDIR, what testing::TempDir() returns), so two build trees testing at
#   once on one machine do not write into each other's files.
function(palpate_add_test)
  cmake_parse_arguments(ARG "" "DIR;NAME" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DIR}/*_test.cc)
  if(NOT _srcs)
    message(FATAL_ERROR "palpate_add_test(DIR ${ARG_DIR}): no *_test.cc in ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DIR}")
  endif()
  set(_name ${ARG_NAME})
  if(NOT _name)
    string(REPLACE "/" "_" _name "${ARG_DIR}")
    set(_name "${_name}_tests")
  endif()
  add_executable(${_name} ${_srcs})
  target_link_libraries(${_name} PRIVATE ${ARG_DEPS} palpate_test_support GTest::gtest GTest::gtest_main)
  target_compile_definitions(${_name} PRIVATE
    PALPATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PALPATE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    PALPATE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/test-tmp)
  gtest_discover_tests(${_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
    ENVIRONMENT "TEST_TMPDIR=${PROJECT_BINARY_DIR}/test-tmp")
endfunction()
