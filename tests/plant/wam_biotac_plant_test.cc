// WamBioTacPlant (plant/wam_biotac_plant.h), on the pattern of Drake's adder_test: its ports and sizes, no direct
// feedthrough (every output is a function of the state), its 31 continuous states at rest under the holding torque,
// and the contact: none in free space, a force and fluid pressure that grow as the object is moved into the facet,
// and the coarse dynamics mesh within a few percent of the fine one.
#include "plant/wam_biotac_plant.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "plant/materials.h"
#include "systems/framework/context.h"

namespace palpate {
namespace {

// A slab of material whose surface is the plane through the rest pose's facet origin moved by s (m) along the
// facet normal z_P (outward), its outward normal facing the facet (-z_P). The facet origin lies under the skin's
// outer surface: the skin touches from s of about +2 mm.
std::shared_ptr<const CompliantObject> SlabAtFacet(const char* material, double s) {
  WamBioTacPlantConfig probe;
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0.5, 0.0, -0.5);  // 0.3 m below the facet: no contact
  probe.object = std::make_shared<AluminumPlate>(far);
  probe.mesh.num_patches = 100;
  const WamBioTacPlant plant(probe);
  auto context = plant.CreateDefaultContext();
  const Eigen::Isometry3d X_WB = context->EvalOutput<Eigen::Isometry3d>(plant.biotac_pose_port());
  const Eigen::Isometry3d X_WP = X_WB * FacetInBioTac(probe.arm);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d z = X_WP.linear().col(2);
  // z_O = -z_P, x_O along x_P (a proper rotation: y_O = z_O x x_O).
  X_WO.linear().col(0) = X_WP.linear().col(0);
  X_WO.linear().col(2) = -z;
  X_WO.linear().col(1) = (-z).cross(Eigen::Vector3d(X_WP.linear().col(0)));
  X_WO.translation() = X_WP.translation() + s * z;
  return std::make_shared<CompliantSlab>(MaterialByName(material), X_WO);
}

WamBioTacPlantConfig Config(std::shared_ptr<const CompliantObject> object, int patches, int dynamics_patches = 0) {
  WamBioTacPlantConfig c;
  c.object = std::move(object);
  c.mesh.num_patches = patches;
  c.dynamics_patches = dynamics_patches;
  return c;
}

TEST(WamBioTacPlantTest, PortsAndNoDirectFeedthrough) {
  const WamBioTacPlant plant(Config(std::make_shared<AluminumPlate>(), 100));
  ASSERT_EQ(plant.num_input_ports(), 1);
  EXPECT_EQ(plant.torque_port().size(), 7);
  ASSERT_EQ(plant.num_output_ports(), 10);
  const std::pair<const char*, int> sizes[] = {
      {"encoders", 14},          {"link_angles", 7},    {"biotac_velocity", 6},    {"contact_wrench_B", 6},
      {"object_indentation", 2}, {"fluid_pressure", 1}, {"fluid_pressure_rate", 1}};
  for (const auto& [name, size] : sizes) EXPECT_EQ(plant.output(name).description().size, size) << name;
  for (const char* name : {"biotac_pose", "skin_state", "contact"}) EXPECT_NO_THROW(plant.output(name)) << name;
  for (int k = 0; k < plant.num_output_ports(); ++k) {
    EXPECT_FALSE(plant.output_dependencies(k).DependsOnInput(0)) << plant.output_description(k).name;
  }
  EXPECT_TRUE(plant.derivative_dependencies().DependsOnInput(0));  // the torque acts through the derivatives
  EXPECT_EQ(plant.num_continuous_states(), WamBioTacPlant::kNumStates);
  EXPECT_EQ(WamBioTacPlant::kNumStates, 31);
  EXPECT_EQ(plant.num_discrete_states(), 0);
  EXPECT_THROW(WamBioTacPlant(WamBioTacPlantConfig{}), std::invalid_argument);  // no object
  WamBioTacPlantConfig bad = Config(std::make_shared<AluminumPlate>(), 100);
  bad.q0 = Eigen::VectorXd::Zero(6);
  EXPECT_THROW(WamBioTacPlant{bad}, std::invalid_argument);
}

TEST(WamBioTacPlantTest, AtRestUnderTheHoldingTorqueInFreeSpace) {
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0.5, 0.0, -0.5);  // 0.3 m below the facet
  const WamBioTacPlant plant(Config(std::make_shared<AluminumPlate>(far), 100));
  auto context = plant.CreateDefaultContext();
  context->FixInputPort(plant.torque_port(), plant.initial_hold_torque());
  const Eigen::VectorXd q0 = WamPressingPose();
  EXPECT_LT((Eigen::VectorXd(context->EvalVectorOutput(plant.link_angles_port())) - q0).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::VectorXd enc = context->EvalVectorOutput(plant.encoders_port());
  EXPECT_EQ(enc.tail(7), Eigen::VectorXd::Zero(7));  // drive rates
  Eigen::VectorXd xdot(WamBioTacPlant::kNumStates);
  context->CalcTimeDerivatives(xdot);
  std::printf("at rest: max |xdot| = %.3e\n", xdot.cwiseAbs().maxCoeff());
  EXPECT_LT(xdot.cwiseAbs().maxCoeff(), 1e-6);  // held still: no velocity, no acceleration
  EXPECT_EQ(Eigen::VectorXd(context->EvalVectorOutput(plant.contact_wrench_B_port())), Eigen::VectorXd::Zero(6));
  EXPECT_EQ(context->EvalVectorOutput(plant.fluid_pressure_port())[0], 0.0);
  // A torque other than the hold accelerates the arm.
  Eigen::VectorXd tau = plant.initial_hold_torque();
  tau[0] += 1.0;
  context->FixInputPort(plant.torque_port(), tau);
  context->CalcTimeDerivatives(xdot);
  EXPECT_GT(xdot.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(WamBioTacPlantTest, ContactGrowsAsTheObjectMovesIntoTheFacet) {
  double last_force = -1, last_pressure = -1;
  int touching = 0;
  for (double s_mm : {3.0, 1.5, 1.0, 0.5, 0.0, -0.5, -1.0}) {
    const WamBioTacPlant plant(Config(SlabAtFacet("neoprene_50a", 1e-3 * s_mm), 300));
    auto context = plant.CreateDefaultContext();
    const SkinContactResult& r = context->EvalOutput<SkinContactResult>(plant.contact_port());
    const double p = context->EvalVectorOutput(plant.fluid_pressure_port())[0];
    const Eigen::Vector3d F_B = Eigen::VectorXd(context->EvalVectorOutput(plant.contact_wrench_B_port())).tail<3>();
    const Eigen::Vector3d z_P_B = FacetInBioTac(plant.config().arm).linear().col(2);
    std::printf("surface at %+.1f mm: normal force %.4f N, fluid pressure %.1f Pa, F_B . z_P %.4f N\n", s_mm,
                r.normal_force, p, F_B.dot(z_P_B));
    if (s_mm >= 3.0) {
      EXPECT_EQ(r.normal_force, 0.0);
      EXPECT_EQ(p, 0.0);
    }
    EXPECT_GE(r.normal_force, last_force) << s_mm;
    EXPECT_GE(p, last_pressure) << s_mm;
    if (r.normal_force > 0) {
      ++touching;
      EXPECT_LT(F_B.dot(z_P_B), 0.0) << s_mm;  // the object pushes the facet back along -z_P
      EXPECT_GT(p, 0.0) << s_mm;
    }
    last_force = r.normal_force;
    last_pressure = p;
  }
  EXPECT_GE(touching, 4);
  EXPECT_GT(last_force, 10.0);
}

// At one pose the mechanics on 200 patches give a force 9-13% above the 800-patch mesh's and a fluid pressure 5-10%
// above (measured from 4 to 70 N): near, not equal; the sensor's skin state keeps the fine mesh.
TEST(WamBioTacPlantTest, CoarseDynamicsMeshIsNearTheFineMesh) {
  const auto slab = SlabAtFacet("neoprene_50a", 0.0);  // about 16 N
  const WamBioTacPlant fine(Config(slab, 800));
  const WamBioTacPlant coarse(Config(slab, 800, 200));
  EXPECT_NE(&coarse.dynamics_contact(), &coarse.skin_contact());
  EXPECT_EQ(&fine.dynamics_contact(), &fine.skin_contact());
  auto cf = fine.CreateDefaultContext();
  auto cc = coarse.CreateDefaultContext();
  const double F_fine = cf->EvalOutput<SkinContactResult>(fine.contact_port()).normal_force;
  const double F_coarse = cc->EvalOutput<SkinContactResult>(coarse.contact_port()).normal_force;
  const double p_fine = cf->EvalVectorOutput(fine.fluid_pressure_port())[0];
  const double p_coarse = cc->EvalVectorOutput(coarse.fluid_pressure_port())[0];
  std::printf("800 patches: %.4f N %.1f Pa; mechanics on 200: %.4f N %.1f Pa\n", F_fine, p_fine, F_coarse, p_coarse);
  ASSERT_GT(F_fine, 5.0);
  EXPECT_NEAR(F_coarse / F_fine, 1.0, 0.15);
  EXPECT_NEAR(p_coarse / p_fine, 1.0, 0.12);
  EXPECT_NE(F_coarse, F_fine);  // two meshes really
  // The sensor's skin state keeps the fine mesh's patches.
  EXPECT_EQ(cc->EvalOutput<SkinState>(coarse.skin_state_port()).compression.size(), fine.skin_mesh()->num_patches());
}

}  // namespace
}  // namespace palpate
