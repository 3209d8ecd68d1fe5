# The test examples.palpate_version (script mode: -DPALPATE=<program> -DVERSION=<project version> -DSOURCE_DIR):
# `palpate --version` exits 0 and prints one line "palpate VERSION (commit C)", C a commit of SOURCE_DIR's git
# history (its 40 hex digits, "-dirty" when the build saw uncommitted changes) or "unknown" outside a git checkout.
cmake_minimum_required(VERSION 3.22)
execute_process(COMMAND "${PALPATE}" --version RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "palpate --version exited ${_rc} (stdout '${_out}', stderr '${_err}')")
endif()
string(REPLACE "." "\\." _version_re "${VERSION}")
if(NOT _out MATCHES "^palpate ${_version_re} \\(commit ([0-9a-f]+(-dirty)?|unknown)\\)\n$")
  message(FATAL_ERROR "palpate --version printed '${_out}', expected 'palpate ${VERSION} (commit <hash>)'")
endif()
set(_commit "${CMAKE_MATCH_1}")
string(REGEX REPLACE "-dirty$" "" _hash "${_commit}")
find_program(_git git)
if(_git)
  execute_process(COMMAND ${_git} -C "${SOURCE_DIR}" rev-parse --is-inside-work-tree RESULT_VARIABLE _in_git
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(_git AND _in_git EQUAL 0)
  # A checkout: the commit is one of its history's (HEAD may have moved on since the build).
  string(LENGTH "${_hash}" _n)
  if(_commit STREQUAL "unknown" OR NOT _n EQUAL 40)
    message(FATAL_ERROR "palpate --version names commit '${_commit}' in a git checkout: expected 40 hex digits")
  endif()
  execute_process(COMMAND ${_git} -C "${SOURCE_DIR}" cat-file -e "${_hash}^{commit}" RESULT_VARIABLE _known
                  ERROR_QUIET)
  if(NOT _known EQUAL 0)
    message(FATAL_ERROR "palpate --version names commit ${_hash}, which is no commit of ${SOURCE_DIR}")
  endif()
elseif(_git AND NOT _commit STREQUAL "unknown")
  message(FATAL_ERROR "palpate --version names commit '${_commit}' outside a git checkout: expected 'unknown'")
endif()
message(STATUS "palpate --version: ${_out}")
