# The version and git commit of a build, in the generated header palpate_version.h (systems/common/version.h.in).
#
# Included by the project: palpate_version_header(TARGET) adds the target palpate_version_header, which runs this
# file as a script at every build, and gives TARGET the generated header (PRIVATE include directory). The header is
# rewritten only when the version or the commit changed, so an unchanged tree recompiles nothing.
#
# As a script (cmake -DIN=... -DOUT=... -DSOURCE_DIR=... -DPALPATE_VERSION=... -P PalpateVersion.cmake): writes OUT
# from IN with the commit of SOURCE_DIR ("unknown" without git or outside a checkout, "-dirty" appended when
# tracked files differ from the commit).
if(CMAKE_SCRIPT_MODE_FILE)
  set(PALPATE_GIT_COMMIT "unknown")
  find_program(_palpate_git git)
  if(_palpate_git)
    execute_process(COMMAND "${_palpate_git}" -C "${SOURCE_DIR}" rev-parse HEAD
      OUTPUT_VARIABLE _commit RESULT_VARIABLE _rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(_rc EQUAL 0 AND _commit MATCHES "^[0-9a-f]+$")
      set(PALPATE_GIT_COMMIT "${_commit}")
      execute_process(COMMAND "${_palpate_git}" -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
        OUTPUT_VARIABLE _changes RESULT_VARIABLE _rc ERROR_QUIET)
      if(_rc EQUAL 0 AND NOT _changes STREQUAL "")
        string(APPEND PALPATE_GIT_COMMIT "-dirty")
      endif()
    endif()
  endif()
  configure_file("${IN}" "${OUT}" @ONLY)
  return()
endif()

set(_palpate_version_script "${CMAKE_CURRENT_LIST_FILE}")

function(palpate_version_header target)
  set(_dir "${PROJECT_BINARY_DIR}/generated")
  set(_out "${_dir}/palpate_version.h")
  if(NOT TARGET palpate_version_header)
    add_custom_target(palpate_version_header
      COMMAND "${CMAKE_COMMAND}" "-DIN=${PROJECT_SOURCE_DIR}/systems/common/version.h.in" "-DOUT=${_out}"
              "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DPALPATE_VERSION=${PROJECT_VERSION}"
              -P "${_palpate_version_script}"
      BYPRODUCTS "${_out}"
      COMMENT "palpate: version ${PROJECT_VERSION}, git commit of ${PROJECT_SOURCE_DIR}"
      VERBATIM)
  endif()
  add_dependencies(${target} palpate_version_header)
  target_include_directories(${target} PRIVATE "${_dir}")
endfunction()
