#include "plant/skin_contact.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "plant/biotac_core_geometry.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A pose of O in W that is not the identity, so every test also checks the frame bookkeeping.
Eigen::Isometry3d SomeObjectPose() {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(0.4, -0.1, 0.25);
  return X_WO;
}

// A flat square punch: nx x nx patches over side x side, facing -z of B, whose outer face is the plane z_B = 0.
std::shared_ptr<SkinMesh> FlatPunchMesh(int nx, double side) {
  auto m = std::make_shared<SkinMesh>();
  const int n = nx * nx;
  m->position.resize(3, n);
  m->normal.resize(3, n);
  m->area.setConstant(n, side * side / n);
  m->outer_area = m->area;
  const double H = m->fluid_gap + m->skin_thickness;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nx; ++j) {
      m->position.col(i * nx + j) =
          Eigen::Vector3d((i + 0.5) * side / nx - side / 2, (j + 0.5) * side / nx - side / 2, H);
      m->normal.col(i * nx + j) = -Eigen::Vector3d::UnitZ();
    }
  return m;
}

// A sphere of core radius R (outer radius R + 1.6 mm) centred at B's origin, Fibonacci points of equal area.
std::shared_ptr<SkinMesh> SphereMesh(int n, double R) {
  auto m = std::make_shared<SkinMesh>();
  m->position.resize(3, n);
  m->normal.resize(3, n);
  const double H = m->fluid_gap + m->skin_thickness;
  m->area.setConstant(n, 4 * kPi * R * R / n);
  m->outer_area.setConstant(n, 4 * kPi * (R + H) * (R + H) / n);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) * 2.0 / n, r = std::sqrt(1 - z * z);
    const Eigen::Vector3d u(r * std::cos(golden * i), r * std::sin(golden * i), z);
    m->normal.col(i) = u;
    m->position.col(i) = R * u;
  }
  return m;
}

SkinContactOptions RigidSkinNoFluid() {
  SkinContactOptions o;
  o.rigid_skin = true;
  o.fluid_coupling = false;
  o.damping_reference_frequency = 0.0;
  return o;
}

TEST(SkinContactTest, RigidFlatPunchOnFoundationGivesKAdelta) {
  const auto mesh = FlatPunchMesh(40, 8e-3);
  const SkinContact contact(mesh, RigidSkinNoFluid());
  const CompliantSlab slab(MaterialByName("polyurethane_30a"), SomeObjectPose());
  SkinState skin;
  skin.Resize(mesh);
  SkinContactResult r;
  for (double delta : {0.1e-3, 0.5e-3, 2e-3}) {
    Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();
    X_OB.translation() = Eigen::Vector3d(0.002, -0.001, -delta);
    contact.Evaluate(slab.X_WO() * X_OB, Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &skin, &r);
    const double F = slab.foundation_stiffness() * 64e-6 * delta;
    EXPECT_NEAR(r.normal_force, F, 0.02 * F) << delta;
    EXPECT_NEAR(r.F_B_W.tail<3>().dot(slab.X_WO().linear().col(2)), F, 0.02 * F);
    EXPECT_NEAR(r.contact_area, 64e-6, 1e-12);
    EXPECT_NEAR(r.max_indentation, delta, 1e-12);
    // Uniform pressure about the punch centre: no moment about it.
    const Eigen::Vector3d p_center = slab.X_WO() * X_OB * Eigen::Vector3d::Zero();
    const Eigen::Vector3d M_center =
        r.F_B_W.head<3>() - (p_center - (slab.X_WO() * X_OB).translation()).cross(r.F_B_W.tail<3>());
    EXPECT_LT(M_center.norm(), 1e-9 * F);
    // The object gets the opposite wrench (about its own origin).
    const Eigen::Vector3d r_OB = (slab.X_WO() * X_OB).translation() - slab.X_WO().translation();
    EXPECT_LT((r.F_O_W.tail<3>() + r.F_B_W.tail<3>()).norm(), 1e-12);
    EXPECT_LT((r.F_O_W.head<3>() + r.F_B_W.head<3>() + r_OB.cross(r.F_B_W.tail<3>())).norm(), 1e-12);
  }
}

TEST(SkinContactTest, RigidSphereOnFoundationGivesPiKRdeltaSquared) {
  const double R = 5e-3, Rout = R + 1.6e-3;
  const auto mesh = SphereMesh(60000, R);
  const SkinContact contact(mesh, RigidSkinNoFluid());
  const CompliantSlab slab(MaterialByName("neoprene_50a"), SomeObjectPose());
  SkinState skin;
  skin.Resize(mesh);
  SkinContactResult r;
  const double k = slab.foundation_stiffness();
  for (double delta : {0.1e-3, 0.2e-3, 0.3e-3}) {
    Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();
    X_OB.translation() = Eigen::Vector3d(0, 0, Rout - delta);
    contact.Evaluate(slab.X_WO() * X_OB, Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &skin, &r);
    const double F_small = kPi * k * Rout * delta * delta;                                // the small-depth closed form
    const double F_exact = kPi * k * (Rout * delta * delta - delta * delta * delta / 3);  // Winkler, any depth
    std::printf("sphere on foundation: delta %.2f mm  F %.5f N  piKRd^2 %.5f N (%.2f%%)  exact %.5f N (%.2f%%)\n",
                delta * 1e3, r.normal_force, F_small, 100 * (r.normal_force / F_small - 1), F_exact,
                100 * (r.normal_force / F_exact - 1));
    EXPECT_NEAR(r.normal_force, F_small, 0.02 * F_small) << delta;
    EXPECT_NEAR(r.normal_force, F_exact, 0.01 * F_exact) << delta;
    EXPECT_NEAR(r.contact_area, kPi * (2 * Rout * delta - delta * delta), 0.03 * kPi * 2 * Rout * delta);
  }
}

TEST(SkinContactTest, SkinAndObjectShareThePenetrationAsSpringsInSeries) {
  // One flat patch; its normal tilted by theta from the object's normal in the second half of the test.
  for (double theta : {0.0, 0.5}) {
    auto mesh = FlatPunchMesh(1, 1e-3);
    SkinContactOptions opt;
    opt.fluid_coupling = false;
    opt.damping_reference_frequency = 0.0;
    const SkinContact contact(mesh, opt);
    const CompliantSlab slab(MaterialByName("polyurethane_30a"));
    SkinState skin;
    skin.Resize(mesh);
    SkinContactResult r;
    const double k_o = slab.foundation_stiffness(), c = std::cos(theta);
    auto press = [&](double delta) {
      Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
      X_WB.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
      const Eigen::Vector3d q = X_WB.linear() * mesh->position.col(0) + 1.6e-3 * X_WB.linear() * mesh->normal.col(0);
      X_WB.translation() = Eigen::Vector3d(0, 0, -q.z() - delta);
      contact.Evaluate(X_WB, Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &skin, &r);
      return std::make_pair(skin.contact_pressure[0], skin.compression[0]);
    };
    for (double delta : {0.2e-3, 0.8e-3, 1.5e-3}) {
      const auto [p, s] = press(delta);
      EXPECT_NEAR(r.normal_force, p * 1e-6 * c, 1e-12 * r.normal_force);
      const double w = p / k_o;
      double ds;
      // Equilibrium: the same pressure in both springs, and the two deflections add up to the penetration.
      EXPECT_NEAR(contact.SkinCompression(p, &ds), s, 1e-12);
      EXPECT_NEAR(w + s / c, delta, 1e-10) << theta << " " << delta;
      // Incremental share: dw/ddelta = k_s / (k_s + k_o) with the skin's tangent stiffness along nu,
      // k_s = c / (ds/dtau) (series springs).
      const double h = 1e-8;
      const double w_plus = press(delta + h).first / k_o, w_minus = press(delta - h).first / k_o;
      const double k_s = c / ds;
      EXPECT_NEAR((w_plus - w_minus) / (2 * h), k_s / (k_s + k_o), 1e-4) << theta << " " << delta;
    }
  }
}

TEST(SkinContactTest, SkinLawIsSmoothAndZeroAtZeroStress) {
  const SkinContact contact(FlatPunchMesh(1, 1e-3));
  double ds;
  EXPECT_EQ(contact.SkinCompression(0.0, &ds), 0.0);
  EXPECT_EQ(ds, 0.0);
  EXPECT_EQ(contact.SkinCompression(-1e4, &ds), 0.0);
  // Soft while the gap is open, ~g0 at a few tau0, then the bottomed stiffness k_a.
  EXPECT_NEAR(contact.SkinCompression(0.02e6, &ds), 0.45e-3, 0.05e-3);
  EXPECT_NEAR(contact.SkinCompression(0.2e6, &ds), 1.0e-3 + 0.2e6 / 10e9, 0.01e-3);
  EXPECT_NEAR(1.0 / ds, 10e9, 0.05 * 10e9);
  // Derivative matches finite differences everywhere (C1, no kinks).
  for (double tau = 1.0; tau < 0.3e6; tau *= 1.7) {
    double d0, dp, dm;
    contact.SkinCompression(tau, &d0);
    const double h = 1e-6 * tau;
    const double fd = (contact.SkinCompression(tau + h, &dp) - contact.SkinCompression(tau - h, &dm)) / (2 * h);
    EXPECT_NEAR(fd, d0, 1e-5 * d0 + 1e-18) << tau;
  }
}

TEST(SkinContactTest, EvaluateAllocatesNothingAfterTheFirstCall) {
  const auto mesh = BioTacCoreGeometry().MakeSkinMesh();
  const SkinContact contact(mesh);
  const CompliantSlab slab(MaterialByName("polyurethane_50oo"), SomeObjectPose());
  SkinState skin;
  skin.Resize(mesh);
  SkinContactWorkspace ws = contact.MakeWorkspace();
  SkinContactResult r;
  Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();
  X_OB.linear() = Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X_OB.translation() = Eigen::Vector3d(0, 0, 5e-3);
  Vector6d V;
  V << 0.1, -0.2, 0.05, 0.01, 0.003, -0.02;
  const Eigen::Vector3d shear(1e-4, 2e-4, 0);
  contact.Evaluate(slab.X_WO() * X_OB, V, slab, shear, &ws, &skin, &r);
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 20; ++i) {
      X_OB.translation().z() -= 0.1e-3;
      contact.Evaluate(slab.X_WO() * X_OB, V, slab, shear, &ws, &skin, &r);
      contact.CalcShearRate(slab.X_WO() * X_OB, V, shear, r);
    }
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_GT(r.num_contact_patches, 50);
  EXPECT_TRUE(r.converged);
}

TEST(SkinContactTest, WorkspacesAreIndependentAndTheWarmStartChangesNothing) {
  // Two callers (e.g. two threads) interleaving different states on one SkinContact, each with its own workspace,
  // get exactly what a cold evaluation gives.
  const auto mesh = BioTacCoreGeometry().MakeSkinMesh();
  const SkinContact contact(mesh);
  const CompliantSlab slab(MaterialByName("polyurethane_30a"));
  SkinState skin;
  skin.Resize(mesh);
  SkinContactWorkspace a = contact.MakeWorkspace(), b = contact.MakeWorkspace();
  SkinContactResult ra, rb, cold;
  auto pose = [](double depth) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitY()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0, 0, 6.0e-3 - depth);
    return X;
  };
  for (int i = 0; i < 30; ++i) {
    contact.Evaluate(pose(1e-3 + 2e-5 * i), Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &a, &skin, &ra);
    contact.Evaluate(pose(3e-3 - 3e-5 * i), Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &b, &skin, &rb);
  }
  SkinContactWorkspace fresh = contact.MakeWorkspace();
  contact.Evaluate(pose(1e-3 + 2e-5 * 29), Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &fresh, &skin, &cold);
  EXPECT_GT(ra.normal_force, 0.5);
  EXPECT_NEAR(ra.normal_force, cold.normal_force, 1e-8 * cold.normal_force);
  EXPECT_NEAR(ra.fluid_pressure, cold.fluid_pressure, 1e-7 * cold.fluid_pressure);
  EXPECT_GT(rb.normal_force, ra.normal_force);
}

TEST(SkinContactTest, JointNewtonAgreesWithTheNestedSolveAlongAPress) {
  // The joint Newton iteration (the fast path) and the safeguarded nested solve solve the same equations: along a
  // warm-started press into every material, tilted so that the contact edge sweeps over patches, force, pressure
  // and volume agree to solver tolerance. (Steps of 50 um between calls are far larger than an integrator's, so the
  // joint iteration often hands over to the nested one here; the counts printed say how often.)
  const auto mesh = BioTacCoreGeometry().MakeSkinMesh();
  SkinContactOptions nested_options;
  nested_options.joint_newton = false;
  const SkinContact joint(mesh), nested(mesh, nested_options);
  SkinState skin;
  skin.Resize(mesh);
  auto pose = [](double depth) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(kPi / 6 + 0.1, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                 Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitX()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0, 0, 6.5e-3 - depth);
    return X;
  };
  for (const char* name : {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo", "polyurethane_30oo"}) {
    const CompliantSlab slab(MaterialByName(name));
    SkinContactWorkspace a = joint.MakeWorkspace(), b = nested.MakeWorkspace();
    SkinContactResult ra, rb;
    double worst = 0.0, F_max = 0.0;
    long joint_iterations = 0, nested_iterations = 0;
    Vector6d V = Vector6d::Zero();
    V(5) = -2e-3;
    for (int i = 0; i < 300 && rb.normal_force < 12.0; ++i) {
      const double depth = 0.5e-3 + 0.05e-3 * i;
      joint.Evaluate(pose(depth), V, slab, Eigen::Vector3d(1e-4, 0, 0), &a, &skin, &ra);
      nested.Evaluate(pose(depth), V, slab, Eigen::Vector3d(1e-4, 0, 0), &b, &skin, &rb);
      ASSERT_TRUE(ra.converged && rb.converged) << name << " at depth " << depth;
      worst = std::max(worst, std::abs(ra.normal_force - rb.normal_force) / (1.0 + rb.normal_force));
      worst = std::max(worst, std::abs(ra.fluid_pressure - rb.fluid_pressure) / (1.0 + rb.fluid_pressure));
      worst = std::max(worst, std::abs(ra.displaced_volume - rb.displaced_volume) / (1e-12 + rb.displaced_volume));
      joint_iterations += ra.inner_iterations;
      nested_iterations += rb.inner_iterations;
      F_max = rb.normal_force;
    }
    std::printf("%-18s up to %.1f N: worst relative difference %.2e; column evaluations joint %ld, nested %ld\n", name,
                F_max, worst, joint_iterations, nested_iterations);
    EXPECT_GT(F_max, 10.0) << name;
    EXPECT_LT(worst, 1e-6) << name;
  }
}

// The fluid pressure's rate (what BioTacSensor's pressure knots interpolate with) against central differences of
// P along the same motion, on every material, tilted so that the contact edge sweeps over patches: moving along the
// object's normal (where it is exact to first order) and along a twist with rotation (where the obliquity's rate,
// which it neglects, enters).
TEST(SkinContactTest, FluidPressureRateMatchesTheChangeOfPressure) {
  const auto mesh = BioTacCoreGeometry().MakeSkinMesh();
  const SkinContact contact(mesh);
  SkinState skin;
  skin.Resize(mesh);
  Eigen::Isometry3d X0 = Eigen::Isometry3d::Identity();
  X0.linear() = Eigen::AngleAxisd(kPi / 6 + 0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
  auto advanced = [](const Eigen::Isometry3d& X, const Vector6d& V, double dt) {
    Eigen::Isometry3d out = X;
    const Eigen::Vector3d w = V.head<3>() * dt;
    if (w.norm() > 0) out.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * X.linear();
    out.translation() = X.translation() + V.tail<3>() * dt;  // B's origin moves with v
    return out;
  };
  Vector6d along_normal = Vector6d::Zero(), twist = Vector6d::Zero();
  along_normal(5) = -5e-3;  // 5 mm/s into the slab
  twist << 0.05, -0.08, 0.0, 1e-3, 0.5e-3, -4e-3;
  for (const char* name : {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo", "polyurethane_30oo"}) {
    const CompliantSlab slab(MaterialByName(name));
    for (double depth : {1.5e-3, 4e-3}) {
      Eigen::Isometry3d X = X0;
      X.translation() = Eigen::Vector3d(0, 0, 6.5e-3 - depth);
      for (const Vector6d& V : {along_normal, twist}) {
        SkinContactWorkspace ws = contact.MakeWorkspace();
        SkinContactResult r, r_plus, r_minus;
        const double dt = 1e-4;
        contact.Evaluate(advanced(X, V, dt), V, slab, Eigen::Vector3d::Zero(), &ws, &skin, &r_plus);
        contact.Evaluate(advanced(X, V, -dt), V, slab, Eigen::Vector3d::Zero(), &ws, &skin, &r_minus);
        contact.Evaluate(X, V, slab, Eigen::Vector3d::Zero(), &ws, &skin, &r);
        const double fd = (r_plus.fluid_pressure - r_minus.fluid_pressure) / (2 * dt);
        ASSERT_GT(r.fluid_pressure, 100.0) << name;
        const double tol = (&V == &along_normal ? 0.002 : 0.03) * std::abs(fd) + 1.0;
        EXPECT_NEAR(r.fluid_pressure_rate, fd, tol) << name << " depth " << depth;
        std::printf("%-18s depth %.1f mm %s: dP/dt %.4g Pa/s, central difference %.4g\n", name, depth * 1e3,
                    V(0) == 0 ? "normal" : "twist ", r.fluid_pressure_rate, fd);
      }
    }
  }
}

// The object damping fades in with the elastic pressure: a rigid punch touching neoprene at 10 mm/s gets almost no
// force at a 10 nm penetration (the elastic force there is ~1 mN), where a full-strength dashpot would already
// push with newtons; deep in, the damping is about its full (Kelvin-Voigt) value.
TEST(SkinContactTest, ObjectDampingFadesInFromFirstTouch) {
  const auto mesh = FlatPunchMesh(10, 8e-3);
  SkinContactOptions faded = RigidSkinNoFluid(), full = RigidSkinNoFluid();
  faded.damping_reference_frequency = full.damping_reference_frequency =
      SkinContactOptions{}.damping_reference_frequency;
  full.damping_onset_pressure = 0.0;
  const SkinContact a(mesh, faded), b(mesh, full);
  const CompliantSlab slab(MaterialByName("neoprene_50a"));
  SkinState skin;
  skin.Resize(mesh);
  Vector6d V = Vector6d::Zero();
  V(5) = -10e-3;  // into the slab
  auto force = [&](const SkinContact& c, double delta, const Vector6d& v) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(0, 0, -delta);
    SkinContactResult r;
    c.Evaluate(X, v, slab, Eigen::Vector3d::Zero(), &skin, &r);
    return r.normal_force;
  };
  const double touch = 1e-8, deep = 0.5e-3;
  const double elastic_touch = force(b, touch, Vector6d::Zero());
  const double damping_full_touch = force(b, touch, V) - elastic_touch;
  const double damping_faded_touch = force(a, touch, V) - elastic_touch;
  EXPECT_GT(damping_full_touch, 1.0);  // N: the jump the fade removes
  EXPECT_LT(damping_faded_touch, 0.01 * damping_full_touch);
  const double damping_full_deep = force(b, deep, V) - force(b, deep, Vector6d::Zero());
  const double damping_faded_deep = force(a, deep, V) - force(a, deep, Vector6d::Zero());
  EXPECT_NEAR(damping_faded_deep, damping_full_deep, 0.05 * damping_full_deep);
  std::printf("damping force at 10 nm: %.3g N full, %.3g N faded (elastic %.3g N); at 0.5 mm: %.3g vs %.3g N\n",
              damping_full_touch, damping_faded_touch, elastic_touch, damping_full_deep, damping_faded_deep);
}

// The clusters' bounding test must keep every patch that touches: at twenty orientations, a slab placed 1 um above
// the skin's deepest quadrature point loads it, and 1 um below it nothing.
TEST(SkinContactTest, BoundingTestKeepsThePatchThatJustTouches) {
  SkinMeshOptions mo;
  mo.num_patches = 200;
  const auto mesh = BioTacCoreGeometry().MakeSkinMesh(mo);
  const SkinContact contact(mesh);
  SkinState skin;
  skin.Resize(mesh);
  SkinContactWorkspace ws = contact.MakeWorkspace();
  SkinContactResult r;
  const double H = mesh->fluid_gap + mesh->skin_thickness;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.linear() =
        Eigen::AngleAxisd(0.37 * trial, Eigen::Vector3d(std::sin(trial), std::cos(1.3 * trial), 0.4).normalized())
            .toRotationMatrix();
    X_WB.translation() = Eigen::Vector3d(0.01 * trial, -0.02, 0.3);
    double z_min = std::numeric_limits<double>::infinity();
    for (int i = 0; i < mesh->num_patches(); ++i)
      for (int j = 0; j < mesh->quadrature_points; ++j) {
        const Eigen::Vector3d p_B = mesh->position.col(i) + H * mesh->normal.col(i) +
                                    mesh->quadrature_offset.col(i * mesh->quadrature_points + j);
        z_min = std::min(z_min, (X_WB * p_B).z());
      }
    for (const double gap : {-1e-6, 1e-6}) {
      Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
      X_WO.translation().z() = z_min + gap;
      const CompliantSlab slab(MaterialByName("neoprene_50a"), X_WO);
      ws.Reset();
      contact.Evaluate(X_WB, Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &ws, &skin, &r);
      if (gap > 0.0) {
        EXPECT_GE(r.num_contact_patches, 1) << "trial " << trial;
        EXPECT_GT(r.normal_force, 0.0) << "trial " << trial;
      } else {
        EXPECT_EQ(r.num_contact_patches, 0) << "trial " << trial;
      }
    }
  }
}

TEST(SkinContactTest, ThrowsOnUnsizedStateAndBadOptions) {
  const auto mesh = FlatPunchMesh(2, 1e-3);
  SkinContactOptions bad;
  bad.stress_scale = -1;
  EXPECT_THROW(SkinContact(mesh, bad), std::invalid_argument);
  const SkinContact contact(mesh);
  SkinState skin;  // not Resize()d
  SkinContactResult r;
  EXPECT_THROW(contact.Evaluate(Eigen::Isometry3d::Identity(), Vector6d::Zero(),
                                CompliantSlab(MaterialByName("aluminum")), Eigen::Vector3d::Zero(), &skin, &r),
               std::invalid_argument);
}

}  // namespace
}  // namespace palpate
