// The seed paper's press (its Figures 9 and 10): the fingertip, facet normal to the surface, pressed
// quasi-statically to 10 N onto each of the five materials: the PDC plateau on hard objects, the envelopment of
// soft ones and the order of the five (docs/skin-model.md).
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "plant/biotac_core_geometry.h"
#include "plant/skin_contact.h"

namespace palpate {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct PressSample {
  double depth, F, V, P, s_facet, s_e17, share3, w_max, area;
};

struct PressSummary {
  std::string material;
  double F_bottom = NAN;  // force when the facet-centre patch reaches 90% of g0
  double V10, w10, area10, share10, e17_10, P10, slope_ratio;
  double F_knee = NAN;  // where dV/dF first falls below 10% of its initial value
  std::vector<PressSample> samples;
};

// Facet normal (0.5, 0, -0.866) turned onto -z_O: a rotation of 30 degrees about y, then `tilt` about x_P of O
// (roll, E7 side down for tilt > 0).
Eigen::Isometry3d PressPose(double depth, double tilt_about_y_O = 0.0) {
  Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();
  X_OB.linear() = (Eigen::AngleAxisd(tilt_about_y_O, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  const Eigen::Vector3d c_B(3.031e-3, 0, -3.330e-3);  // facet centroid (E7-E10)
  const Eigen::Vector3d c_O = X_OB.linear() * c_B;
  X_OB.translation() = Eigen::Vector3d(0, 0, 1.6e-3 - c_O.z() - depth);
  return X_OB;
}

int Nearest(const SkinMesh& m, const Eigen::Vector3d& p) {
  int best = 0;
  for (int i = 1; i < m.num_patches(); ++i)
    if ((m.position.col(i) - p).norm() < (m.position.col(best) - p).norm()) best = i;
  return best;
}

double Interp(const std::vector<PressSample>& s, double F, double PressSample::*field) {
  for (size_t i = 1; i < s.size(); ++i) {
    if (s[i].F >= F) {
      const double t = (F - s[i - 1].F) / (s[i].F - s[i - 1].F);
      return s[i - 1].*field + t * (s[i].*field - s[i - 1].*field);
    }
  }
  return NAN;
}

PressSummary Press(const SkinContact& contact, const CompliantObject& object, double F_max = 10.0, double tilt = 0.0) {
  const SkinMesh& mesh = contact.mesh();
  const Eigen::Vector3d c_B(3.031e-3, 0, -3.330e-3), e17_B(-2.8e-3, 0, -5.08e-3);
  const int i_facet = Nearest(mesh, c_B);
  std::vector<int> near_e17;
  for (int i = 0; i < mesh.num_patches(); ++i)
    if ((mesh.position.col(i) - e17_B).norm() < 1.0e-3) near_e17.push_back(i);
  SkinState skin;
  skin.Resize(contact.shared_mesh());
  SkinContactWorkspace ws = contact.MakeWorkspace();
  SkinContactResult r;
  PressSummary out;
  out.material = object.material().name;
  out.samples.push_back({0, 0, 0, 0, 0, 0, 1, 0, 0});
  const Eigen::Vector3d z_O = object.X_WO().linear().col(2);
  for (double depth = 0.005e-3; depth < 15e-3; depth += 0.005e-3) {
    const Eigen::Isometry3d X_WB = object.X_WO() * PressPose(depth, tilt);
    contact.Evaluate(X_WB, Vector6d::Zero(), object, Eigen::Vector3d::Zero(), &ws, &skin, &r);
    EXPECT_TRUE(r.converged);
    double near = 0.0, e17 = 0.0;
    for (int i = 0; i < mesh.num_patches(); ++i) {
      if (skin.contact_pressure[i] <= 0.0) continue;
      const double c = -(X_WB.linear() * mesh.normal.col(i)).dot(z_O);
      if ((mesh.position.col(i) - c_B).norm() < 3e-3) near += skin.contact_pressure[i] * mesh.outer_area[i] * c;
    }
    for (int i : near_e17) e17 += skin.compression[i] / near_e17.size();
    out.samples.push_back({depth, r.normal_force, r.displaced_volume, r.fluid_pressure, skin.compression[i_facet], e17,
                           r.normal_force > 0 ? near / r.normal_force : 1.0, r.max_indentation, r.contact_area});
    if (r.normal_force > F_max * 1.02) break;
  }
  const auto& s = out.samples;
  const double g0 = mesh.fluid_gap;
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i].s_facet >= 0.9 * g0) {
      const double t = (0.9 * g0 - s[i - 1].s_facet) / (s[i].s_facet - s[i - 1].s_facet);
      out.F_bottom = s[i - 1].F + t * (s[i].F - s[i - 1].F);
      break;
    }
  out.V10 = Interp(s, F_max, &PressSample::V);
  out.w10 = Interp(s, F_max, &PressSample::w_max);
  out.area10 = Interp(s, F_max, &PressSample::area);
  out.share10 = Interp(s, F_max, &PressSample::share3);
  out.e17_10 = Interp(s, F_max, &PressSample::s_e17);
  out.P10 = Interp(s, F_max, &PressSample::P);
  const double initial = Interp(s, 0.5, &PressSample::V) / 0.5;
  const double late = (out.V10 - Interp(s, 3.0, &PressSample::V)) / (F_max - 3.0);
  out.slope_ratio = late / initial;
  for (double F = 0.5; F < F_max - 0.25; F += 0.05) {
    const double slope = (Interp(s, F + 0.25, &PressSample::V) - Interp(s, F - 0.25, &PressSample::V)) / 0.5;
    if (slope < 0.1 * initial) {
      out.F_knee = F;
      break;
    }
  }
  return out;
}

std::vector<PressSummary> PressAll(int num_patches) {
  SkinMeshOptions mo;
  mo.num_patches = num_patches;
  const SkinContact contact(BioTacCoreGeometry().MakeSkinMesh(mo));
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.3, 1, 0).normalized()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(0.5, 0.1, -0.05);
  std::vector<PressSummary> out;
  for (const Material& m : PaperMaterials()) out.push_back(Press(contact, CompliantSlab(m, X_WO)));
  std::printf("\nPress to 10 N, facet normal to the slab, %d patches:\n", contact.mesh().num_patches());
  std::printf("%-18s %8s %8s %9s %9s %8s %9s %8s %9s\n", "material", "F_90%g0", "V10", "V/V_alu", "P10", "w_max10",
              "area10", "share3", "s_E17_10");
  std::printf("%-18s %8s %8s %9s %9s %8s %9s %8s %9s\n", "", "N", "mm^3", "", "kPa", "mm", "mm^2", "", "mm");
  for (const PressSummary& p : out)
    std::printf(
        "%-18s %8.2f %8.1f %9.2f %9.2f %8.3f %9.1f %8.2f %9.3f   dV/dF after 3 N / initial %.3f, V knee at %.2f N\n",
        p.material.c_str(), p.F_bottom, p.V10 * 1e9, p.V10 / out[0].V10, p.P10 * 1e-3, p.w10 * 1e3, p.area10 * 1e6,
        p.share10, p.e17_10 * 1e3, p.slope_ratio, p.F_knee);
  return out;
}

TEST(SkinContactPressTest, FiveMaterialsOrderAsInThePaper) {
  const std::vector<PressSummary> p = PressAll(800);
  ASSERT_EQ(p.size(), 5u);
  const PressSummary& alu = p[0];
  // Object indentation and contact area grow monotonically from aluminium to 30 00.
  for (int i = 1; i < 5; ++i) {
    EXPECT_GT(p[i].w10, p[i - 1].w10) << p[i].material;
    EXPECT_GT(p[i].area10, p[i - 1].area10) << p[i].material;
  }
  // ... on the scale of the materials README's Hertz estimate for 10 N (its depths less the fingertip's 1.4 mm:
  // 0.5 mm neoprene, 1.1 mm 30A, 4.6-8.6 mm the 00 samples). Measured 0.39, 0.89, 3.0 and 4.5 mm. The foundation
  // with the constrained modulus (plant/compliant_object.h) gave 0.16, 0.38, 1.5 and 2.3 mm.
  EXPECT_GT(p[1].w10, 0.25e-3);
  EXPECT_LT(p[1].w10, 0.8e-3);
  EXPECT_GT(p[2].w10, 0.6e-3);
  EXPECT_LT(p[2].w10, 1.6e-3);
  EXPECT_GT(p[4].w10, 3.5e-3);
  EXPECT_LT(p[4].w10, 9e-3);
  // Bottoming of the skin under the facet: lowest on aluminium, near the paper's 2.87 N, later on softer objects.
  EXPECT_GT(alu.F_bottom, 2.0);
  EXPECT_LT(alu.F_bottom, 4.0);
  for (int i = 1; i < 5; ++i) {
    if (std::isnan(p[i].F_bottom)) continue;  // never bottoms before 10 N: later still
    EXPECT_GT(p[i].F_bottom, alu.F_bottom) << p[i].material;
  }
  EXPECT_GT(p[4].F_bottom > 0 ? p[4].F_bottom : 100.0, p[1].F_bottom);
  // Fluid volume: levels off on aluminium, keeps growing on the 00 samples to about twice aluminium's.
  EXPECT_LT(alu.slope_ratio, 0.1);
  EXPECT_GT(p[3].slope_ratio, 3 * alu.slope_ratio);
  EXPECT_GT(p[4].slope_ratio, 3 * alu.slope_ratio);
  for (int i : {3, 4}) {
    EXPECT_GT(p[i].V10 / alu.V10, 1.5) << p[i].material;
    EXPECT_LT(p[i].V10 / alu.V10, 3.0) << p[i].material;
  }
  // Force concentrated under the facet on hard objects, spread (envelopment) on soft ones.
  EXPECT_GT(alu.share10, 0.7);
  EXPECT_LT(p[4].share10, 0.5);
  for (int i = 1; i < 5; ++i) EXPECT_LT(p[i].share10, p[i - 1].share10) << p[i].material;
  // The paper's PDC plateau (2.87 N): aluminium's volume curve bends over in the same range.
  EXPECT_GT(alu.F_knee, 2.0);
  EXPECT_LT(alu.F_knee, 5.0);
  EXPECT_TRUE(std::isnan(p[3].F_knee));  // the 00 samples never level off before 10 N
  EXPECT_TRUE(std::isnan(p[4].F_knee));
  // The skin near E17 compresses far more on the 00 samples.
  EXPECT_GT(p[3].e17_10, 10 * alu.e17_10);
  EXPECT_GT(p[4].e17_10, 10 * alu.e17_10);
  EXPECT_GT(p[4].e17_10, 0.2e-3);
}

TEST(SkinContactPressTest, ResultsConvergeWithThePatchCount) {
  // The default 800 patches against 2000: the paper's signals move by a few percent at most.
  const std::vector<PressSummary> a = PressAll(800), b = PressAll(2000);
  for (int i : {0, 2, 4}) {
    EXPECT_NEAR(a[i].F_bottom, b[i].F_bottom, 0.03 * b[i].F_bottom) << a[i].material;
    EXPECT_NEAR(a[i].V10, b[i].V10, 0.03 * b[i].V10) << a[i].material;
    EXPECT_NEAR(a[i].w10, b[i].w10, 0.03 * b[i].w10 + 1e-6) << a[i].material;
  }
  EXPECT_NEAR(a[4].e17_10, b[4].e17_10, 0.05 * b[4].e17_10);
}

// Compression near E7, E10, E8, E9 after pressing neoprene to about F newtons, pitched and rolled.
struct TiltedPress {
  double s_e7, s_e10, s_e8, s_e9;
};
TiltedPress PressTilted(double pitch_about_y_O, double roll_about_x_O, double F) {
  const SkinContact contact(BioTacCoreGeometry().MakeSkinMesh());
  const CompliantSlab slab(MaterialByName("neoprene_50a"));
  SkinState skin;
  skin.Resize(contact.shared_mesh());
  SkinContactResult r;
  const SkinMesh& m = contact.mesh();
  for (double depth = 0.01e-3; depth < 5e-3; depth += 0.01e-3) {
    Eigen::Isometry3d X_OB = PressPose(depth, pitch_about_y_O);
    X_OB = Eigen::Isometry3d(Eigen::AngleAxisd(roll_about_x_O, Eigen::Vector3d::UnitX())) * X_OB;
    X_OB.translation().z() = PressPose(depth, 0).translation().z();
    contact.Evaluate(X_OB, Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &skin, &r);
    if (r.normal_force >= F) break;
  }
  // Area-weighted mean compression of the patches within 1 mm of the electrode (a small sensing footprint).
  auto at = [&](double x, double y, double z) {
    double sum = 0.0, area = 0.0;
    for (int i = 0; i < m.num_patches(); ++i) {
      if ((m.position.col(i) - 1e-3 * Eigen::Vector3d(x, y, z)).norm() > 1e-3) continue;
      sum += m.area[i] * skin.compression[i];
      area += m.area[i];
    }
    return sum / area;
  };
  return {at(4.763, 0, -2.33), at(1.299, 0, -4.33), at(3.031, -1.95, -3.33), at(3.031, 1.95, -3.33)};
}

TEST(SkinContactPressTest, TiltedPressCompressesTheDeeperSideMore) {
  const double a = 4.0 * kPi / 180;
  const TiltedPress flat = PressTilted(0, 0, 1.0);
  const TiltedPress pitch_plus = PressTilted(a, 0, 1.0), pitch_minus = PressTilted(-a, 0, 1.0);
  const TiltedPress roll_plus = PressTilted(0, a, 1.0);
  std::printf("tilted presses at 1 N (compression, mm): flat E7 %.3f E10 %.3f E8 %.3f E9 %.3f\n", flat.s_e7 * 1e3,
              flat.s_e10 * 1e3, flat.s_e8 * 1e3, flat.s_e9 * 1e3);
  std::printf("  +4 deg about y_O (E7 down): E7 %.3f E10 %.3f;  -4 deg: E7 %.3f E10 %.3f\n", pitch_plus.s_e7 * 1e3,
              pitch_plus.s_e10 * 1e3, pitch_minus.s_e7 * 1e3, pitch_minus.s_e10 * 1e3);
  std::printf("  +4 deg about x_O (E8 down): E8 %.3f E9 %.3f\n", roll_plus.s_e8 * 1e3, roll_plus.s_e9 * 1e3);
  // Facet normal to the surface: E8 and E9 see the same (mirror symmetry), E7 and E10 about the same.
  EXPECT_NEAR(flat.s_e8, flat.s_e9, 1e-3 * flat.s_e8 + 1e-9);
  EXPECT_NEAR(flat.s_e7, flat.s_e10, 0.15 * flat.s_e10);
  // Tilted: the side pushed deeper compresses more, the other less, by tenths of a millimetre.
  EXPECT_GT(pitch_plus.s_e7, pitch_plus.s_e10 + 0.05e-3);
  EXPECT_GT(pitch_plus.s_e7, flat.s_e7 + 0.05e-3);
  EXPECT_LT(pitch_plus.s_e10, flat.s_e10 - 0.05e-3);
  EXPECT_GT(pitch_minus.s_e10, pitch_minus.s_e7 + 0.05e-3);
  EXPECT_GT(roll_plus.s_e8, roll_plus.s_e9 + 0.05e-3);
}

TEST(SkinContactPressTest, SlidingWhilePressedSticksThenSlipsAtMuN) {
  const SkinContact contact(BioTacCoreGeometry().MakeSkinMesh());
  const CompliantSlab slab(MaterialByName("neoprene_50a"),
                           Eigen::Isometry3d(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())));
  SkinState skin;
  skin.Resize(contact.shared_mesh());
  SkinContactWorkspace ws = contact.MakeWorkspace();
  SkinContactResult r;
  // Press to about 5 N.
  double depth = 0.0;
  do {
    depth += 0.01e-3;
    contact.Evaluate(slab.X_WO() * PressPose(depth), Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &ws, &skin, &r);
  } while (r.normal_force < 5.0);
  // Slide along x_O at 5 mm/s, integrating the shear state with explicit Euler.
  const double v = 5e-3, dt = 1e-4, k_t = contact.options().shear_stiffness;
  const Eigen::Vector3d x_W = slab.X_WO().linear().col(0);
  Eigen::Vector3d xi_B = Eigen::Vector3d::Zero();
  Vector6d V_WB = Vector6d::Zero();
  V_WB.tail<3>() = v * x_W;
  double F_early = 0, x_early = 0;
  bool stuck_early = false;
  for (int step = 0; step <= 6000; ++step) {
    const double x = v * step * dt;
    Eigen::Isometry3d X_WB = slab.X_WO() * PressPose(depth);
    X_WB.translation() += x * x_W;
    contact.Evaluate(X_WB, V_WB, slab, xi_B, &ws, &skin, &r);
    EXPECT_NEAR(contact.CalcShearRate(X_WB, V_WB, xi_B, r).norm(), r.shear_rate_B.norm(), 1e-15);
    if (step == 40) {  // 0.2 mm of travel: well inside the stick range mu N / k_t = 1 mm
      F_early = -r.tangential_force_W.dot(x_W);
      x_early = x;
      stuck_early = skin.sticking;
    }
    xi_B += dt * r.shear_rate_B;
  }
  const double F_t = -r.tangential_force_W.dot(x_W), mu = slab.material().friction_dynamic;
  std::printf(
      "sliding on neoprene at N = %.3f N: F_t at 0.2 mm %.3f N (k_t x + c_t v = %.3f N), at 3 mm %.4f N, "
      "mu N = %.4f N\n",
      r.normal_force, F_early, k_t * x_early + contact.options().shear_damping * v, F_t, mu * r.normal_force);
  EXPECT_TRUE(stuck_early);
  EXPECT_NEAR(F_early, k_t * x_early + contact.options().shear_damping * v, 0.03 * F_early);
  EXPECT_FALSE(skin.sticking);
  EXPECT_NEAR(F_t, mu * r.normal_force, 0.02 * mu * r.normal_force);
  EXPECT_LT(r.tangential_force_W.cross(x_W).norm(), 1e-3 * F_t);  // it opposes the sliding direction
  EXPECT_NEAR(skin.shear_displacement.norm(), mu * r.normal_force / k_t, 0.02 * mu * r.normal_force / k_t);
  // Lifted off, the skin springs back over the core.
  for (int step = 0; step < 400; ++step) {
    Eigen::Isometry3d X_WB = slab.X_WO() * PressPose(-2e-3);
    contact.Evaluate(X_WB, Vector6d::Zero(), slab, xi_B, &ws, &skin, &r);
    xi_B += dt * r.shear_rate_B;
  }
  EXPECT_EQ(r.normal_force, 0.0);
  EXPECT_LT(xi_B.norm(), 1e-3 * mu * 5.0 / k_t);
}

TEST(SkinContactPressTest, ObjectDampingResistsPressingAndVanishesAtRest) {
  const SkinContact contact(BioTacCoreGeometry().MakeSkinMesh());
  const CompliantSlab slab(MaterialByName("polyurethane_30a"));
  SkinState skin;
  skin.Resize(contact.shared_mesh());
  SkinContactResult r;
  const Eigen::Isometry3d X = PressPose(1.5e-3);
  Vector6d down = Vector6d::Zero();
  down(5) = -0.01;  // pressing in at 10 mm/s
  contact.Evaluate(X, Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &skin, &r);
  const double F0 = r.normal_force;
  contact.Evaluate(X, down, slab, Eigen::Vector3d::Zero(), &skin, &r);
  const double F_in = r.normal_force;
  contact.Evaluate(X, -down, slab, Eigen::Vector3d::Zero(), &skin, &r);
  const double F_out = r.normal_force;
  std::printf("damping on PU 30A at 1.5 mm: F at rest %.4f N, pressing in at 10 mm/s %.4f N, out %.4f N\n", F0, F_in,
              F_out);
  EXPECT_GT(F_in, F0 * 1.001);
  EXPECT_LT(F_out, F0 * 0.999);
  EXPECT_NEAR(F_in - F0, F0 - F_out, 0.03 * (F_in - F0));  // about linear in the rate
}

}  // namespace
}  // namespace palpate
