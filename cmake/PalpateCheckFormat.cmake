# Run as a script by the lint.clang_format test:
#   cmake -DCLANG_FORMAT=... -DSOURCE_DIR=... -P PalpateCheckFormat.cmake
# Checks every C++ file of the project's own folders against .clang-format (clang-format --dry-run --Werror) and
# names each file that differs. `./dev.sh format` rewrites them.
set(folders systems plant hardware diagrams examples tests)
set(files)
foreach(folder IN LISTS folders)
  file(GLOB_RECURSE found "${SOURCE_DIR}/${folder}/*.cc" "${SOURCE_DIR}/${folder}/*.h")
  list(APPEND files ${found})
endforeach()
list(FILTER files EXCLUDE REGEX "/node_modules/")
list(LENGTH files count)
if(count EQUAL 0)
  message(FATAL_ERROR "format check: no C++ files found under ${SOURCE_DIR}")
endif()
set(bad)
foreach(f IN LISTS files)
  execute_process(COMMAND "${CLANG_FORMAT}" --style=file --dry-run --Werror "${f}"
    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    file(RELATIVE_PATH rel "${SOURCE_DIR}" "${f}")
    list(APPEND bad "${rel}")
  endif()
endforeach()
if(bad)
  list(LENGTH bad nbad)
  list(JOIN bad "\n  " lines)
  message(FATAL_ERROR "format check: ${nbad} of ${count} files differ from .clang-format "
    "(run ./dev.sh format):\n  ${lines}")
endif()
message(STATUS "format check: ${count} files match .clang-format")
