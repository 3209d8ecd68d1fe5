# The installed package (docs/install.md): `cmake --install build --prefix P` puts
#   P/include/palpate/<folder>/*.h          every library's headers, by folder (consumers write the same
#                                           #include "systems/framework/leaf_system.h" lines as palpate does)
#   P/lib/libpalpate_*.a, libpalpate_integrators.so
#   P/lib/cmake/palpate/palpateConfig.cmake, palpateConfigVersion.cmake, palpateTargets*.cmake
#   P/bin/palpate, P/share/palpate/scenarios/*.yaml, P/share/palpate/viewer/ (when the viewer is built)
# and find_package(palpate) gives palpate::<folder library> (palpate_add_library, cmake/PalpateTargets.cmake) and
# palpate::palpate, all of them. The config finds the dependencies again and recreates the helper targets of
# cmake/PalpateDependencies.cmake that the libraries' interfaces name: palpate::simbody (Simbody with -UNDEBUG, for
# the NDEBUG layout trap) and palpate::sundials_headers (SUNDIALS' include folder only; SUNDIALS itself stays hidden
# inside libpalpate_integrators.so).
include(CMakePackageConfigHelpers)

set(PALPATE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/palpate)

# The Simbody/SUNDIALS helpers, exported so that the installed libraries' link interfaces resolve.
set_target_properties(palpate_simbody PROPERTIES EXPORT_NAME simbody)
set_target_properties(palpate_sundials_headers PROPERTIES EXPORT_NAME sundials_headers)
install(TARGETS palpate_simbody palpate_sundials_headers EXPORT palpateTargets)

# palpate::palpate: every library.
get_property(_palpate_libraries GLOBAL PROPERTY PALPATE_LIBRARIES)
add_library(palpate_all INTERFACE)
target_link_libraries(palpate_all INTERFACE ${_palpate_libraries})
set_target_properties(palpate_all PROPERTIES EXPORT_NAME palpate)
add_library(palpate::palpate ALIAS palpate_all)
install(TARGETS palpate_all EXPORT palpateTargets)

# libpalpate_integrators.so is versioned; the installed program finds it next to itself.
set_target_properties(palpate_integrators PROPERTIES VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
file(RELATIVE_PATH _palpate_bin_to_lib ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(palpate PROPERTIES INSTALL_RPATH "$ORIGIN/${_palpate_bin_to_lib}")
install(TARGETS palpate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/diagrams/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/palpate/scenarios
  FILES_MATCHING PATTERN "*.yaml")
if(PALPATE_VIEWER_BUILT)
  install(FILES ${PALPATE_VIEWER_DIR}/viewer.bundle.js ${PALPATE_VIEWER_DIR}/index.html
                ${PALPATE_VIEWER_DIR}/viewer.css DESTINATION ${CMAKE_INSTALL_DATADIR}/palpate/viewer)
endif()

install(EXPORT palpateTargets NAMESPACE palpate:: DESTINATION ${PALPATE_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/palpateConfig.cmake.in
  ${PROJECT_BINARY_DIR}/palpateConfig.cmake INSTALL_DESTINATION ${PALPATE_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/palpateConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/palpateConfig.cmake ${PROJECT_BINARY_DIR}/palpateConfigVersion.cmake
  DESTINATION ${PALPATE_INSTALL_CMAKEDIR})
