# diagrams/: the ready-made diagrams and scenario files.
palpate_add_library(NAME palpate_diagrams DIR . DEPS palpate_framework palpate_primitives palpate_analysis
  palpate_sensors palpate_controllers palpate_perception palpate_plant yaml-cpp)
