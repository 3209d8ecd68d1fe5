# The libFuzzer targets (PALPATE_FUZZ=ON, clang, a build folder of their own: ./dev.sh fuzz). Each target calls one
# reader of untrusted input through its public function; tests/fuzz/corpus/<target>/ holds its seed inputs.
#
# Only the sources the readers need are compiled, not the libraries they live in: the scenario loader and the sweep
# readers are in palpate_diagrams, which links Simbody through the plant. The sources below go into one archive,
# compiled with -ffunction-sections, and each target links with lld and --gc-sections: a target takes only the
# functions its reader reaches, so a function it never calls (RunSweep's RunPress, MakeIntegrator's SUNDIALS
# classes) may refer to code that is not compiled here. A reader that comes to call new code fails to link
# with the undefined symbol: add its source file here.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PALPATE_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()
find_program(PALPATE_LLD ld.lld)
if(NOT PALPATE_LLD)
  message(FATAL_ERROR "PALPATE_FUZZ needs lld (apt-get install lld)")
endif()

# -asan-globals=0: ASan's table of a file's globals refers to every global and so keeps every function alive
# through --gc-sections; the readers' defects are in heap and stack memory, which ASan still checks.
add_compile_options(-O1 -g -fno-omit-frame-pointer -UNDEBUG -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=all -mllvm -asan-globals=0 -ffunction-sections -fdata-sections)

set(_s ${PROJECT_SOURCE_DIR})
add_library(palpate_fuzz_code STATIC
  ${_s}/tests/fuzz/fuzz_input.cc
  ${_s}/systems/common/text_parse.cc
  # The recording reader and the calibration.
  ${_s}/systems/sensors/biotac_recording.cc
  ${_s}/systems/sensors/biotac_recording_writer.cc
  ${_s}/systems/sensors/force_estimator.cc
  ${_s}/systems/sensors/biotac_geometry.cc
  # The scenario loader: the material names, the integrator names, the sensor's knot rates.
  ${_s}/diagrams/scenario.cc
  ${_s}/diagrams/object_spec.cc
  ${_s}/plant/materials.cc
  ${_s}/systems/analysis/integrators/integrator_factory.cc
  ${_s}/systems/sensors/biotac_sensor.cc
  # The sweep's files.
  ${_s}/diagrams/sweep_table.cc
  ${_s}/diagrams/sweep.cc
  ${_s}/diagrams/sweep_merge.cc
  ${_s}/systems/perception/press_features.cc
  # The bridge protocol, both sides.
  ${_s}/hardware/bridge_protocol.cc
  ${_s}/hardware/bridge_server.cc
  ${_s}/hardware/bridge_device.cc
  ${_s}/hardware/stop_reason.cc
  ${_s}/hardware/realtime_platform.cc
  # The robot description reader.
  ${_s}/systems/robot/urdf_robot_description.cc
  ${_s}/systems/robot/wam_parameters.cc)
target_include_directories(palpate_fuzz_code PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(palpate_fuzz_code SYSTEM PRIVATE
  $<TARGET_PROPERTY:SUNDIALS::cvode_static,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:SUNDIALS::arkode_static,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(palpate_fuzz_code PUBLIC Eigen3::Eigen fmt::fmt yaml-cpp ZLIB::ZLIB
  nlohmann_json::nlohmann_json Threads::Threads urdfdom::urdfdom_model)

set(PALPATE_FUZZ_TARGETS recording_fuzzer scenario_fuzzer trace_csv_fuzzer sweep_dir_fuzzer calibration_fuzzer
  bridge_server_fuzzer bridge_client_fuzzer urdf_fuzzer)
foreach(_t ${PALPATE_FUZZ_TARGETS})
  add_executable(${_t} ${_t}.cc)
  target_link_libraries(${_t} PRIVATE palpate_fuzz_code)
  target_link_options(${_t} PRIVATE -fsanitize=fuzzer,address,undefined -fuse-ld=lld -Wl,--gc-sections)
endforeach()
add_custom_target(palpate_fuzzers DEPENDS ${PALPATE_FUZZ_TARGETS})
# The list for ./dev.sh fuzz.
file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "")
foreach(_t ${PALPATE_FUZZ_TARGETS})
  file(APPEND ${CMAKE_BINARY_DIR}/fuzz_targets.txt "${_t}\n")
endforeach()
