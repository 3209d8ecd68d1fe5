#pragma once
// AddPlantBioTacSensor: the BioTac sensor block on a WamBioTacPlant, wired the one way both the simulated
// experiment (diagrams/exploration_diagram.cc) and the emulated WAM (hardware/emulated/emulated_wam_biotac.cc) use.
//
//   WamBioTacPlant                       BioTacSensor
//     skin_state ----------------------> skin_state      (read at the 100 Hz frames only)
//     fluid_pressure ------------------> fluid_pressure  (PAC's pressure)
//     fluid_pressure_rate -------------> fluid_pressure_rate (only with pressure knots)

#include "plant/wam_biotac_plant.h"
#include "systems/framework/diagram_builder.h"
#include "systems/sensors/biotac_sensor.h"

namespace palpate {

/// Adds a BioTacSensor named `name` reading `plant`: PAC from the plant's fluid pressure, interpolated between knots
/// at pac_knot_rate_hz (BioTacSensor::kDefaultKnotRateHz; 0: the pressure at every 2200 Hz PAC sample), and the
/// fine skin state only at the frames.
/// Throws std::invalid_argument (from BioTacSensor) for a knot rate it cannot use.
BioTacSensor& AddPlantBioTacSensor(DiagramBuilder& builder, const WamBioTacPlant& plant,
                                   const BioTacSensorModelConfig& config, double pac_knot_rate_hz,
                                   const std::string& name = "biotac");

}  // namespace palpate
