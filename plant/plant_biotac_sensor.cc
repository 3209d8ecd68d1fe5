#include "plant/plant_biotac_sensor.h"

namespace palpate {

BioTacSensor& AddPlantBioTacSensor(DiagramBuilder& builder, const WamBioTacPlant& plant,
                                   const BioTacSensorModelConfig& config, double pac_knot_rate_hz,
                                   const std::string& name) {
  auto& sensor = builder.AddSystem<BioTacSensor>(name, config, plant.skin_mesh(), /*fluid_pressure_input=*/true,
                                                 pac_knot_rate_hz);
  builder.Connect(plant.skin_state(), sensor.skin_state());
  builder.Connect(plant.fluid_pressure(), sensor.fluid_pressure());
  if (pac_knot_rate_hz > 0) builder.Connect(plant.fluid_pressure_rate(), sensor.fluid_pressure_rate());
  return sensor;
}

}  // namespace palpate
