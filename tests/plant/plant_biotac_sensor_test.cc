// AddPlantBioTacSensor (plant/plant_biotac_sensor.h): the sensor block added under its name and wired to the
// plant's skin state and fluid pressure, and to its pressure rate only when PAC interpolates between knots; the
// diagram then builds with nothing left unconnected.
#include "plant/plant_biotac_sensor.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "systems/framework/diagram.h"
#include "systems/primitives/constant.h"

namespace palpate {
namespace {

WamBioTacPlantConfig FreeSpace() {
  WamBioTacPlantConfig c;
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0.5, 0.0, -0.5);  // 0.3 m below the facet: no contact
  c.object = std::make_shared<AluminumPlate>(far);
  c.mesh.num_patches = 100;
  return c;
}

TEST(PlantBioTacSensorTest, WiredToThePlantWithAndWithoutPressureKnots) {
  for (const double knots : {BioTacSensor::kDefaultKnotRateHz, 0.0}) {
    DiagramBuilder b;
    auto& plant = b.AddSystem<WamBioTacPlant>("plant", FreeSpace());
    BioTacSensor& sensor = AddPlantBioTacSensor(b, plant, BioTacSensorModelConfig{}, knots, "fingertip");
    EXPECT_EQ(sensor.name(), "fingertip");
    EXPECT_TRUE(b.IsConnectedOrExported(sensor.skin_state_port()));
    EXPECT_TRUE(b.IsConnectedOrExported(sensor.fluid_pressure_port()));
    if (knots > 0) {
      EXPECT_TRUE(b.IsConnectedOrExported(sensor.fluid_pressure_rate_port()));
    } else {
      EXPECT_THROW(sensor.fluid_pressure_rate_port(), std::logic_error);  // no knots: no rate input at all
    }
    EXPECT_FALSE(b.IsConnectedOrExported(plant.torque_port()));
    auto& hold = b.AddSystem<Constant>("hold", plant.initial_hold_torque());
    b.Connect(hold.y_port(), plant.torque_port());
    EXPECT_NO_THROW(b.Build("plant_and_sensor")) << knots;  // every input connected, the sensor's included
  }
}

TEST(PlantBioTacSensorTest, AKnotRateTheSensorCannotUseIsRefused) {
  DiagramBuilder b;
  auto& plant = b.AddSystem<WamBioTacPlant>("plant", FreeSpace());
  EXPECT_THROW(AddPlantBioTacSensor(b, plant, BioTacSensorModelConfig{}, 250.0), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
