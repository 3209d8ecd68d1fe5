// Fuzz target: LoadUrdfRobot, the robot description reader (a strict pass over every number of the URDF, urdfdom's
// parser, the model's checks, and the drive YAML beside it). An input is the URDF, a line "%%%", then the drive
// file (a missing second part leaves no drive file, which the reader must refuse too). A refusal (std::exception)
// is the expected outcome of a bad file; anything else is a defect.
#include <cstdio>
#include <exception>

#include "systems/robot/urdf_robot_description.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = palpate::fuzz::SplitParts(palpate::fuzz::AsText(data, size));
  const std::string urdf = palpate::fuzz::WriteInput("robot.urdf", parts[0]);
  const std::string drives = palpate::UrdfDriveFilePath(urdf);
  if (parts.size() > 1) {
    palpate::fuzz::WriteInput("robot.drives.yaml", parts[1]);
  } else {
    std::remove(drives.c_str());
  }
  try {
    (void)palpate::LoadUrdfRobot(urdf);
  } catch (const std::exception&) {}
  return 0;
}
