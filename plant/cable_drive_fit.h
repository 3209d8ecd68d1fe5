#pragma once
// FitCableStiffness: the fit of the WAM's cable-drive springs to the seed paper's Figure 9 (about 15 mm of
// encoder-measured indentation at 10 N on aluminium = cable stretch + about 1.4 mm of skin, so 13.5 mm of arm
// deflection). Rule: k_j = s * CableStiffnessRule(tau_cont,j) = s * tau_cont,j^2 (wam_parameters.h); s is the one
// number fitted. The deflection is the nonlinear static one (Newton on the link equilibrium, gravity's change with
// q included) of the facet origin along the facet normal, with the drives locked at the angles that hold the arm
// at the pose against gravity, under a force of the given size pushing the facet back along -z_P (the reaction of
// the surface it presses on). Uses DhRobotModel (no Simbody); wam_multibody_test checks it through Simbody.

#include <array>

#include <Eigen/Core>

#include "systems/robot/wam_parameters.h"

namespace palpate {

struct CableFitResult {
  double scale = 0.0;                 ///< s (1/rad)
  std::array<double, 7> stiffness{};  ///< k_j = s CableStiffnessRule(tau_cont,j) (N m/rad)
  double deflection = 0.0;            ///< at the fitted s (m)
  int iterations = 0;
};

/// Facet deflection (m, positive = pushed back) with the drives locked, for config.cable_stiffness.
double CalcLockedDriveFacetDeflection(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q,
                                      double force);

/// Fits s so that CalcLockedDriveFacetDeflection(q_press, force) = target. Throws std::runtime_error if it fails.
CableFitResult FitCableStiffness(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q_press,
                                 double force = 10.0, double target = 0.0135);

}  // namespace palpate
