# systems/: the framework and the blocks. Includes nothing of plant/, hardware/ or diagrams/.
# Strict parsing of values from text, shared by every reader of options and files.
palpate_add_library(NAME palpate_common DIR common DEPS fmt::fmt)
# The version and git commit of the build (systems/common/version.h), from a header generated at every build.
include(PalpateVersion)
palpate_version_header(palpate_common)
palpate_add_library(NAME palpate_framework DIR framework DEPS Eigen3::Eigen fmt::fmt palpate_common)
palpate_add_library(NAME palpate_primitives DIR primitives DEPS palpate_framework)
# The integrators, with SUNDIALS linked statically inside and hidden (docs/debian-build.md, trap 3).
palpate_add_library(NAME palpate_integrators DIR analysis/integrators SHARED DEPS fmt::fmt palpate_sundials_headers)
get_target_property(_integrators_type palpate_integrators TYPE)
if(NOT _integrators_type STREQUAL "INTERFACE_LIBRARY")
  target_link_libraries(palpate_integrators PRIVATE palpate_sundials_static)
endif()
palpate_add_library(NAME palpate_analysis DIR analysis DEPS palpate_framework palpate_integrators)
# The robot's parameters, its Eigen model and the URDF reader (urdfdom, the drive file through yaml-cpp).
palpate_add_library(NAME palpate_robot DIR robot DEPS Eigen3::Eigen fmt::fmt palpate_common urdfdom::urdfdom_model
  yaml-cpp)
palpate_add_library(NAME palpate_sensors DIR sensors DEPS palpate_framework ZLIB::ZLIB nlohmann_json::nlohmann_json)
palpate_add_library(NAME palpate_controllers DIR controllers DEPS palpate_framework palpate_robot palpate_sensors)
palpate_add_library(NAME palpate_perception DIR perception DEPS palpate_framework palpate_sensors)
