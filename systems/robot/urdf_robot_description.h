#pragma once
// The robot from a description file: a URDF (read by urdfdom) and its drive file (YAML), turned into the WamConfig
// that the Simbody plant, the fast dynamics and the controllers' DhRobotModel are all built from.
// robots/wam7_bh280_biotac.urdf is the default WAM in this form; docs/robot-description.md says what goes where.
//
// What the URDF must look like (each rule is checked, and a file that breaks one is refused naming the element):
//   - The root link is the arm base, frame 0 (W), fixed to the world: no <inertial>.
//   - A chain of exactly 7 revolute joints from the root, each with <axis xyz="0 0 1">, <limit lower upper effort
//     velocity> and optionally <dynamics damping friction> (viscous N m s/rad, Coulomb N m; absent means 0, as in
//     URDF). The link frames are the DH frames turned by their joint, L_i = F_(i-1) Rz(q_i), so that joint 1's
//     <origin> is the identity and joint i+1's is the fixed part of standard-DH row i, Tz(d_i) Tx(a_i) Rx(alpha_i):
//     xyz="a_i 0 d_i" rpy="alpha_i 0 0".
//   - Link 7 has one fixed child joint, to the tool plate (DH frame 7): its origin is DH row 7 in the same form.
//   - Below the tool plate, only fixed joints: each link with an <inertial> is a body welded to link 7, each link
//     becomes a frame of its own name. A tool needs a body "biotac" (the frame of the BioTac's electrodes) and a
//     frame "facet"; no link below the tool plate means the bare arm.
//   - Every arm link has an <inertial>; masses > 0, inertias positive definite and physically possible (each
//     principal moment at most the sum of the other two), every number finite.
// The drive file is the URDF's path with ".urdf" replaced by ".drives.yaml"; it holds what URDF has no element for
// (reflected rotor inertias, cable stiffness and damping, the Coulomb smoothing, gravity, the hold gains), each
// joint by its URDF name.
//
// Errors throw std::invalid_argument: "FILE: <joint name="j3">: <axis xyz="0 1 0">: what is wrong" for the URDF,
// "FILE:LINE: key: what is wrong" for the drive file.

#include <string>

#include "systems/robot/wam_parameters.h"

namespace palpate {

/// Reads `urdf_path` and its drive file into a WamConfig (tool given body by body: WamConfig::tool).
WamConfig LoadUrdfRobot(const std::string& urdf_path);

/// The drive file that belongs to a URDF: "x/wam.urdf" -> "x/wam.drives.yaml".
std::string UrdfDriveFilePath(const std::string& urdf_path);

}  // namespace palpate
