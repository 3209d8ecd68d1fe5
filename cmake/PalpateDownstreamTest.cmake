# The test install.downstream (script mode, registered in tests/CMakeLists.txt): the round trip of a user of the
# installed package (docs/install.md).
#   1. cmake --install BINARY_DIR into a fresh prefix outside the source and build trees;
#   2. the installed CMake files name neither tree (nothing of the build leaks into the package);
#   3. examples/downstream, copied next to the prefix, is configured with CMAKE_PREFIX_PATH=prefix only (no package
#      registry), must find palpate in the prefix, builds, and its compile lines name neither tree;
#   4. its program runs and checks its own results; the installed `palpate --version` runs from the prefix.
# Arguments: -DSOURCE_DIR -DBINARY_DIR -DGENERATOR -DCXX_COMPILER [-DCOMPILER_LAUNCHER] [-DWORK_DIR]
cmake_minimum_required(VERSION 3.22)
foreach(_arg SOURCE_DIR BINARY_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${_arg})
    message(FATAL_ERROR "PalpateDownstreamTest.cmake: -D${_arg}=... is required")
  endif()
endforeach()

# A folder of its own, outside both trees, the same for one build tree (so a compiler cache can serve a second run).
if(NOT WORK_DIR)
  set(_tmp "$ENV{TMPDIR}")
  if(NOT _tmp)
    set(_tmp /tmp)
  endif()
  string(MD5 _key "${BINARY_DIR}")
  string(SUBSTRING "${_key}" 0 10 _key)
  set(WORK_DIR "${_tmp}/palpate-downstream-${_key}")
endif()
foreach(_tree "${SOURCE_DIR}" "${BINARY_DIR}")
  string(FIND "${WORK_DIR}/" "${_tree}/" _at)
  if(_at EQUAL 0)
    message(FATAL_ERROR "the work folder ${WORK_DIR} is inside ${_tree}: the leak checks need it outside")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
set(_prefix "${WORK_DIR}/prefix")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run_step what)
  string(TIMESTAMP _t0 "%s")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
  string(TIMESTAMP _t1 "%s")
  math(EXPR _dt "${_t1} - ${_t0}")
  if(NOT _rc EQUAL 0)
    message("${_out}")
    message(FATAL_ERROR "install.downstream: ${what} failed (exit ${_rc}); its folder is kept: ${WORK_DIR}")
  endif()
  message(STATUS "${what}: ok, ${_dt} s")
  set(step_output "${_out}" PARENT_SCOPE)
endfunction()

# Refuses any file under `dir` (matching `glob`) that names the source or the build tree.
function(check_no_tree_paths what dir glob)
  file(GLOB_RECURSE _files "${dir}/${glob}")
  if(NOT _files)
    message(FATAL_ERROR "install.downstream: ${what}: no ${glob} under ${dir}")
  endif()
  foreach(_f ${_files})
    file(READ "${_f}" _text)
    foreach(_tree "${SOURCE_DIR}" "${BINARY_DIR}")
      string(FIND "${_text}" "${_tree}/" _at)
      if(NOT _at EQUAL -1)
        message(FATAL_ERROR "install.downstream: ${what}: ${_f} names ${_tree}/ (the build's own tree leaks "
                            "into what a user of the package sees)")
      endif()
    endforeach()
  endforeach()
endfunction()

# 1-2. Install, and the package names neither tree.
run_step("cmake --install into ${_prefix}" "${CMAKE_COMMAND}" --install "${BINARY_DIR}" --prefix "${_prefix}")
file(GLOB_RECURSE _config "${_prefix}/*/palpateConfig.cmake")
if(NOT _config)
  message(FATAL_ERROR "install.downstream: no palpateConfig.cmake under ${_prefix}")
endif()
get_filename_component(_config_dir "${_config}" DIRECTORY)
check_no_tree_paths("the installed package" "${_config_dir}" "*.cmake")
foreach(_header systems/framework/leaf_system.h systems/analysis/simulator.h plant/wam_biotac_plant.h
                diagrams/exploration_diagram.h systems/common/version.h)
  if(NOT EXISTS "${_prefix}/include/palpate/${_header}")
    message(FATAL_ERROR "install.downstream: ${_prefix}/include/palpate/${_header} was not installed")
  endif()
endforeach()

# 3. The downstream project, copied out of the source tree, against the prefix only.
file(COPY "${SOURCE_DIR}/examples/downstream/" DESTINATION "${WORK_DIR}/src")
set(_configure "${CMAKE_COMMAND}" -S "${WORK_DIR}/src" -B "${WORK_DIR}/build" -G "${GENERATOR}"
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${_prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
if(COMPILER_LAUNCHER)
  list(APPEND _configure -DCMAKE_CXX_COMPILER_LAUNCHER=${COMPILER_LAUNCHER})
endif()
run_step("configure examples/downstream" ${_configure})
file(STRINGS "${WORK_DIR}/build/CMakeCache.txt" _palpate_dir REGEX "^palpate_DIR:")
string(REGEX REPLACE "^palpate_DIR:[A-Z]+=" "" _palpate_dir "${_palpate_dir}")
if(NOT _palpate_dir STREQUAL _config_dir)
  message(FATAL_ERROR "install.downstream: the downstream project found palpate in '${_palpate_dir}', not in the "
                      "prefix's ${_config_dir}")
endif()
run_step("build examples/downstream" "${CMAKE_COMMAND}" --build "${WORK_DIR}/build")
check_no_tree_paths("the downstream compile lines" "${WORK_DIR}/build" "compile_commands.json")

# 4. Run it; the installed program runs from the prefix (its libpalpate_integrators.so found next to it).
run_step("run downstream_demo" "${WORK_DIR}/build/downstream_demo")
message("${step_output}")
run_step("installed palpate --version" "${_prefix}/bin/palpate" --version)
if(NOT step_output MATCHES "^palpate [0-9]+\\.[0-9]+\\.[0-9]+ \\(commit ")
  message(FATAL_ERROR "install.downstream: the installed palpate --version printed '${step_output}'")
endif()
find_program(_ldd ldd)
if(_ldd)
  foreach(_exe "${_prefix}/bin/palpate" "${WORK_DIR}/build/downstream_demo")
    execute_process(COMMAND ${_ldd} "${_exe}" OUTPUT_VARIABLE _libs ERROR_VARIABLE _libs)
    if(NOT _libs MATCHES "libpalpate_integrators[^\n]*=> ${_prefix}/")
      message(FATAL_ERROR "install.downstream: ${_exe} does not load libpalpate_integrators from ${_prefix}:\n"
                          "${_libs}")
    endif()
  endforeach()
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
