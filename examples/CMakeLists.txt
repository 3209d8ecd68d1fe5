# examples/: the palpate command-line program (examples/palpate/) and small worked examples (examples/*.cc, one
# program each).
file(GLOB _palpate_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/palpate/*.cc)
add_executable(palpate ${_palpate_srcs})
target_include_directories(palpate PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(palpate PRIVATE palpate_diagrams palpate_primitives palpate_analysis palpate_perception
  palpate_hardware palpate_hardware_emulated CLI11::CLI11 Threads::Threads)

file(GLOB _example_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(_src ${_example_srcs})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE palpate_diagrams palpate_primitives palpate_analysis)
endforeach()
