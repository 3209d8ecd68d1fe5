# hardware/: the hardware-clock executor and devices; needs nothing of plant/ ...
palpate_add_library(NAME palpate_hardware DIR . DEPS palpate_framework palpate_primitives palpate_controllers palpate_sensors
  nlohmann_json::nlohmann_json Threads::Threads)
# ... except the emulated device, which steps the simulated robot: it lives alone in hardware/emulated.
palpate_add_library(NAME palpate_hardware_emulated DIR emulated DEPS palpate_hardware palpate_plant palpate_analysis)
