# examples/: the palpate command-line program and small worked examples.
file(GLOB _example_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(_src ${_example_srcs})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE palpate_diagrams palpate_primitives palpate_analysis)
endforeach()
