// The seed paper's sensor signatures, from the real skin contact (plant/skin_contact.h) through the BioTac sensor
// model (systems/sensors/biotac_sensor_model.h), pressing the facet quasi-statically into the five materials:
// PDC plateaus on hard objects and saturates higher on soft ones (Figure 10); E17 changes far more on soft ones
// (Figure 11); E7-E10 respond first and symmetrically with the facet normal, and tilts make the pairs differ with
// the signs Table 1 corrects.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "plant/biotac_core_geometry.h"
#include "plant/compliant_object.h"
#include "plant/materials.h"
#include "plant/skin_contact.h"
#include "systems/sensors/biotac_sensor_model.h"

namespace palpate {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Reading {
  double force = 0, pdc = 0;
  std::array<double, 19> E{};
};

class Press {
 public:
  Press() : mesh_(core_.MakeSkinMesh()), contact_(mesh_), ws_(contact_.MakeWorkspace()), sensor_({}, mesh_) {
    skin_.Resize(mesh_);
    rest_ = Sense();
  }

  // The facet facing down (R_WB = Ry(30 deg)), its undeformed skin `depth` into the object's surface z_O = 0.
  Reading At(const CompliantObject& object, double depth) {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.linear() = Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitY()).matrix();
    const Eigen::Vector3d p_P = X_WB.linear() * Eigen::Vector3d(3.031e-3, 0, -3.330e-3);
    X_WB.translation() = Eigen::Vector3d(-p_P.x(), -p_P.y(), core_.layer_thickness() - depth - p_P.z());
    contact_.Evaluate(X_WB, Vector6d::Zero(), object, Eigen::Vector3d::Zero(), &ws_, &skin_, &result_);
    Reading r = Sense();
    r.force = result_.normal_force;
    return r;
  }
  // The reading when the press first reaches `force` (bisection on depth).
  Reading AtForce(const CompliantObject& object, double force) {
    double lo = 0, hi = 12e-3;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (At(object, mid).force < force ? lo : hi) = mid;
    }
    return At(object, hi);
  }
  // Drop from rest (counts fall under compression: a positive drop is compression).
  double Drop(const Reading& r, int electrode) const { return rest_.E[electrode - 1] - r.E[electrode - 1]; }
  double PdcRise(const Reading& r) const { return r.pdc - rest_.pdc; }
  // Turns the facet frame's axis x_P (world: R_WB y_B) or y_P into world axes for tilting objects.
  static Eigen::Vector3d FacetAxisW(int axis) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitY()).matrix();
    return axis == 0 ? R * Eigen::Vector3d(0, 1, 0) : R * Eigen::Vector3d(0.866, 0, 0.5);
  }

 private:
  Reading Sense() {
    Reading r;
    sensor_.ElectrodeValues(skin_, &r.E);
    r.pdc = sensor_.pdc_rest() + sensor_.config().pdc_counts_per_pa * skin_.fluid_pressure;
    return r;
  }
  BioTacCoreGeometry core_;
  std::shared_ptr<const SkinMesh> mesh_;
  SkinContact contact_;
  SkinContactWorkspace ws_;
  BioTacSensorModel sensor_;
  SkinState skin_;
  SkinContactResult result_;
  Reading rest_;
};

std::unique_ptr<CompliantObject> Slab(const std::string& material,
                                      const Eigen::Isometry3d& X = Eigen::Isometry3d::Identity()) {
  if (material == "aluminum") return std::make_unique<AluminumPlate>(X);
  return std::make_unique<CompliantSlab>(MaterialByName(material), X);
}

TEST(SensorSignaturesTest, PdcPlateausOnHardAndKeepsRisingOnSoft) {
  Press press;
  auto hard = Slab("aluminum");
  auto soft = Slab("polyurethane_30oo");
  const double h3 = press.PdcRise(press.AtForce(*hard, 3.0)), h10 = press.PdcRise(press.AtForce(*hard, 10.0));
  const double s3 = press.PdcRise(press.AtForce(*soft, 3.0)), s10 = press.PdcRise(press.AtForce(*soft, 10.0));
  std::printf("PDC rise (counts): aluminium %.0f at 3 N, %.0f at 10 N; 30 00 %.0f at 3 N, %.0f at 10 N\n", h3, h10, s3,
              s10);
  EXPECT_LT(h10 - h3, 0.5 * h3);          // aluminium: most of the rise is over by 3 N (the plateau)
  EXPECT_GT(s10 - s3, 2.0 * (h10 - h3));  // 30 00 keeps rising after 3 N
  EXPECT_GT(s10, 1.3 * h10);              // and saturates higher
}

TEST(SensorSignaturesTest, E17ChangesFarMoreOnSoftSamples) {
  Press press;
  std::vector<double> drops, ratios;
  for (const char* m : {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo", "polyurethane_30oo"}) {
    auto slab = Slab(m);
    const Reading r = press.AtForce(*slab, 8.0);
    drops.push_back(press.Drop(r, 17));
    const double facet = 0.25 * (press.Drop(r, 7) + press.Drop(r, 8) + press.Drop(r, 9) + press.Drop(r, 10));
    ratios.push_back(drops.back() / facet);
    std::printf("E17 drop at 8 N on %-18s %7.1f counts (E7-E10 mean drop %.1f, ratio %.3f)\n", m, drops.back(), facet,
                ratios.back());
  }
  // The 00 samples envelop the fingertip: E17, 6 mm proximal of the facet, is pressed harder, both in counts and
  // relative to the facet electrodes E7-E10 (the paper's cue: "comparing this change with the relative magnitude of
  // impedance changes in the central four electrodes"). Relative to E7-E10 it grows from each material to the next.
  // In counts at the same true force it grows up to 50 00; 30 00 then spreads its load over a still larger area and
  // reads within 15% of 50 00 (measured 124 and 116 counts): the two 00 samples saturate together, as the
  // SKIN-MODEL prototype's 0.4-0.6 mm of E17 compression for both. At the same estimated force, as the controller
  // holds it, 30 00 carries more true force and drops more (results.md of `palpate experiment`).
  for (std::size_t i = 1; i < ratios.size(); ++i) EXPECT_GT(ratios[i], ratios[i - 1]) << "material " << i;
  for (std::size_t i = 1; i < 4; ++i) EXPECT_GT(drops[i], drops[i - 1]) << "material " << i;
  EXPECT_NEAR(drops[4], drops[3], 0.15 * drops[3]);
  EXPECT_GT(drops[4], 1.3 * drops[2]);
  EXPECT_GT(drops[4], 1.5 * std::max(1.0, drops[0]));
  EXPECT_GT(ratios[4], 2.5 * ratios[0]);
  EXPECT_GT(ratios[3], 2.0 * ratios[1]);
}

TEST(SensorSignaturesTest, FacetElectrodesRespondFirstAndSymmetrically) {
  Press press;
  auto slab = Slab("neoprene_50a");
  const Reading r = press.AtForce(*slab, 0.5);
  double facet_min = 1e9, others_max = 0;
  for (int k = 7; k <= 10; ++k) facet_min = std::min(facet_min, press.Drop(r, k));
  for (int k = 1; k <= 19; ++k)
    if (k < 7 || k > 10) others_max = std::max(others_max, press.Drop(r, k));
  EXPECT_GT(facet_min, 5.0);
  EXPECT_GT(facet_min, 3.0 * others_max);
  // E8/E9 mirror each other across the midline; E7 (distal, near the facet's rim) reads a little less than E10.
  EXPECT_LT(std::abs(press.Drop(r, 8) - press.Drop(r, 9)), 0.15 * facet_min);
  EXPECT_LT(std::abs(press.Drop(r, 7) - press.Drop(r, 10)), 0.4 * facet_min);
}

// A surface tilted so that one side of the facet sits deeper compresses that side more: its count is lower, and
// Table 1 then turns the facet so the other (higher-count, less compressed) side goes deeper, which undoes the tilt.
TEST(SensorSignaturesTest, TiltsMakeThePairsDifferWithTheSignsTable1Corrects) {
  Press press;
  const double angle = 4.0 * kPi / 180.0;
  struct Case {
    int axis;     // tilt about x_P (E7/E10 differ) or y_P (E8/E9 differ)
    double sign;  // direction of the tilt
  };
  for (const Case c : {Case{0, +1}, Case{0, -1}, Case{1, +1}, Case{1, -1}}) {
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.linear() = Eigen::AngleAxisd(c.sign * angle, Press::FacetAxisW(c.axis)).matrix();
    auto slab = Slab("neoprene_50a", X_WO);
    const Reading r = press.AtForce(*slab, 1.0);
    auto flat_slab = Slab("neoprene_50a");
    const Reading flat = press.AtForce(*flat_slab, 1.0);
    // With the facet facing down, x_P = +y_W and y_P = +x_W. Turning the object by +angle about x_P (= y_W) lowers
    // the surface on the +y_P side (E7's) and raises it under E10; turning it about y_P (= x_W) raises the surface
    // on the +x_P side (E9's, x_P points from E8 to E9).
    const int deeper = c.axis == 0 ? (c.sign > 0 ? 10 : 7) : (c.sign > 0 ? 9 : 8);
    const int other = c.axis == 0 ? (c.sign > 0 ? 7 : 10) : (c.sign > 0 ? 8 : 9);
    // The tilt moves the pair's difference toward the deeper side by more than 10 counts (relative to the flat
    // press, which already has E7 and E10 a few counts apart).
    const double shift =
        (press.Drop(r, deeper) - press.Drop(r, other)) - (press.Drop(flat, deeper) - press.Drop(flat, other));
    EXPECT_GT(shift, 10.0) << "axis " << c.axis << " sign " << c.sign << ": E" << deeper << " " << press.Drop(r, deeper)
                           << " vs E" << other << " " << press.Drop(r, other);
    // With raw counts (which fall under compression), the deeper side reads lower: Table 1 then steps the angle
    // that moves the other (higher-count) side deeper, undoing the tilt.
    EXPECT_LT(r.E[deeper - 1] - flat.E[deeper - 1], r.E[other - 1] - flat.E[other - 1]);
  }
}

}  // namespace
}  // namespace palpate
