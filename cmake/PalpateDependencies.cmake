# Every external dependency is found here, and the three Debian traps of docs/debian-build.md are handled here once,
# so no target has to remember them.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(Simbody REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode arkode)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# urdfdom 3.0 (Debian's liburdfdom-dev): the robot description reader. Its CMake config (no version file) defines
# urdfdom::urdfdom_model, which brings urdfdom_headers, console_bridge and TinyXML along.
find_package(urdfdom REQUIRED)
if(PALPATE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(orocos_kdl REQUIRED)
endif()
if(PALPATE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Trap 1 (NDEBUG changes Simbody's class layout) and trap 2 (no `using namespace SimTK`, enforced by review):
# every target that includes Simbody headers links palpate::simbody, which re-enables the assert layout.
add_library(palpate_simbody INTERFACE)
target_link_libraries(palpate_simbody INTERFACE SimTKsimbody SimTKmath SimTKcommon)
# (Installed, the Simbody targets found again by palpateConfig.cmake carry the include folder.)
target_include_directories(palpate_simbody SYSTEM INTERFACE $<BUILD_INTERFACE:${Simbody_INCLUDE_DIR}>)
target_compile_options(palpate_simbody INTERFACE -UNDEBUG -DEIGEN_NO_DEBUG)
add_library(palpate::simbody ALIAS palpate_simbody)

# Trap 3 (libSimTKmath exports SUNDIALS 2007 symbols with another ABI): SUNDIALS is linked statically INTO a shared
# library of palpate's own (systems/analysis/sundials) with --exclude-libs,ALL and -Bsymbolic, so its references bind
# inside it whatever the link order of the program, and Simbody's CPodes keeps its private copy.
# Only that library may link this target.
add_library(palpate_sundials_static INTERFACE)
target_link_libraries(palpate_sundials_static INTERFACE
  SUNDIALS::arkode_static SUNDIALS::cvode_static)
target_link_options(palpate_sundials_static INTERFACE "LINKER:--exclude-libs,ALL" "LINKER:-Bsymbolic")

# The integrators' headers include SUNDIALS headers (types of their members), but nothing may link SUNDIALS beside
# palpate_integrators: this target carries only SUNDIALS' include folder, and palpate_integrators links it PUBLIC.
add_library(palpate_sundials_headers INTERFACE)
target_include_directories(palpate_sundials_headers SYSTEM INTERFACE
  $<TARGET_PROPERTY:SUNDIALS::cvode_static,INTERFACE_INCLUDE_DIRECTORIES>)
