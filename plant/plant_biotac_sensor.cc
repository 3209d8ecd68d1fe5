#include "plant/plant_biotac_sensor.h"

namespace palpate {

BioTacSensor& AddPlantBioTacSensor(DiagramBuilder& builder, const WamBioTacPlant& plant,
                                   const BioTacSensorModelConfig& config, double pac_knot_rate_hz,
                                   const std::string& name) {
  auto& sensor =
      builder.AddSystem<BioTacSensor>(name, config, plant.skin_mesh(), /*fluid_pressure_input=*/true, pac_knot_rate_hz);
  builder.Connect(plant.skin_state_port(), sensor.skin_state_port());
  builder.Connect(plant.fluid_pressure_port(), sensor.fluid_pressure_port());
  if (pac_knot_rate_hz > 0) builder.Connect(plant.fluid_pressure_rate_port(), sensor.fluid_pressure_rate_port());
  return sensor;
}

}  // namespace palpate
