# Run as a script by the lint.test_layout test:
#   cmake -DSOURCE_DIR=... -P PalpateCheckLayout.cmake
# Checks the rule of docs/conventions.md ("Tests mirror the sources"): every library source file has its test,
#   systems/<area>/<name>.cc       -> tests/<area>/<name>_test.cc
#   plant/<name>.cc                -> tests/plant/<name>_test.cc
#   hardware/[emulated/]<name>.cc  -> tests/hardware/<name>_test.cc
#   diagrams/<name>.cc             -> tests/diagrams/<name>_test.cc
# and so has every header without a .cc of its own (templates, inline code), except the headers listed below, which
# hold only declarations: pure interfaces, enums and plain structs. Names each file whose test is missing.
cmake_minimum_required(VERSION 3.22)
set(exempt_headers
  # Pure interfaces (abstract classes): their implementations' tests exercise them.
  hardware/arm_device.h
  hardware/device.h
  hardware/tactile_device.h
  hardware/trace_source.h
  systems/robot/robot_model.h
  # The integrator interface; MakeIntegrator is defined in integrator_factory.cc (integrator_factory_test.cc).
  systems/analysis/integrator.h
  # Plain data: an enum, a frame, the skin's mesh and state.
  systems/framework/crossing_direction.h
  systems/sensors/biotac_frame.h
  systems/sensors/skin_state.h)

# The test a source file's rule asks for (relative to SOURCE_DIR).
function(palpate_mirrored_test source out)
  get_filename_component(dir "${source}" DIRECTORY)
  get_filename_component(name "${source}" NAME_WE)
  if(dir MATCHES "^systems/(.+)$")
    set(test_dir "tests/${CMAKE_MATCH_1}")
  elseif(dir MATCHES "^hardware(/emulated)?$")
    set(test_dir "tests/hardware")
  else()
    set(test_dir "tests/${dir}")
  endif()
  set(${out} "${test_dir}/${name}_test.cc" PARENT_SCOPE)
endfunction()

set(folders systems plant hardware diagrams)
set(sources)
foreach(folder IN LISTS folders)
  file(GLOB_RECURSE found RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/${folder}/*.cc" "${SOURCE_DIR}/${folder}/*.h")
  list(APPEND sources ${found})
endforeach()
list(SORT sources)
list(LENGTH sources count)
if(count EQUAL 0)
  message(FATAL_ERROR "layout check: no library sources found under ${SOURCE_DIR}")
endif()

foreach(h IN LISTS exempt_headers)
  if(NOT EXISTS "${SOURCE_DIR}/${h}")
    message(FATAL_ERROR "layout check: ${h} is exempt in cmake/PalpateCheckLayout.cmake but does not exist")
  endif()
endforeach()

set(missing)
set(checked 0)
foreach(src IN LISTS sources)
  if(src MATCHES "\\.h$")
    string(REGEX REPLACE "\\.h$" ".cc" cc "${src}")
    # A header with its .cc is covered by the .cc's test; an exempt header needs none.
    if(EXISTS "${SOURCE_DIR}/${cc}" OR src IN_LIST exempt_headers)
      continue()
    endif()
  endif()
  palpate_mirrored_test("${src}" test)
  math(EXPR checked "${checked} + 1")
  if(NOT EXISTS "${SOURCE_DIR}/${test}")
    list(APPEND missing "${src} has no test ${test}")
  endif()
endforeach()

if(missing)
  list(LENGTH missing nmissing)
  list(JOIN missing "\n  " lines)
  message(FATAL_ERROR "layout check: ${nmissing} of ${checked} library files have no mirrored test "
    "(docs/conventions.md, \"Tests mirror the sources\"):\n  ${lines}")
endif()
message(STATUS "layout check: all ${checked} library files have their mirrored test")
