#include "plant/materials.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace palpate {
namespace {

TEST(MaterialsTest, TheFivePaperMaterialsFromTheCsv) {
  // ../shared/data/materials/materials.csv, column E_MPa_suggested, poisson, friction_static, friction_dynamic.
  struct Row {
    const char* name;
    double E_MPa, nu, mu_s, mu_d;
  };
  const Row rows[] = {{"aluminum", 68900, 0.33, 0.7, 0.6},
                      {"neoprene_50a", 2.5, 0.49, 1.0, 0.8},
                      {"polyurethane_30a", 0.9, 0.49, 1.0, 0.8},
                      {"polyurethane_50oo", 0.15, 0.49, 1.0, 0.8},
                      {"polyurethane_30oo", 0.08, 0.49, 1.0, 0.8}};
  ASSERT_EQ(PaperMaterials().size(), 5u);
  for (const Row& r : rows) {
    const Material& m = MaterialByName(r.name);
    EXPECT_DOUBLE_EQ(m.youngs_modulus, r.E_MPa * 1e6) << r.name;
    EXPECT_DOUBLE_EQ(m.poisson_ratio, r.nu) << r.name;
    EXPECT_DOUBLE_EQ(m.friction_static, r.mu_s) << r.name;
    EXPECT_DOUBLE_EQ(m.friction_dynamic, r.mu_d) << r.name;
    EXPECT_GT(m.loss_factor, 0.0);
  }
  // Ordered hardest first.
  for (size_t i = 1; i < PaperMaterials().size(); ++i)
    EXPECT_LT(PaperMaterials()[i].youngs_modulus, PaperMaterials()[i - 1].youngs_modulus);
}

TEST(MaterialsTest, EffusivityTellsMetalFromRubber) {
  const double e_al = MaterialByName("aluminum").effusivity();
  EXPECT_NEAR(e_al, std::sqrt(200.0 * 2700.0 * 900.0), 1e-9);
  EXPECT_GT(e_al, 20000.0);
  for (const char* rubber : {"neoprene_50a", "polyurethane_30a", "polyurethane_50oo", "polyurethane_30oo"}) {
    const double e = MaterialByName(rubber).effusivity();
    EXPECT_GT(e, 400.0) << rubber;
    EXPECT_LT(e, 900.0) << rubber;
  }
}

TEST(MaterialsTest, UnknownNameThrowsListingTheKnownOnes) {
  try {
    MaterialByName("steel");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("steel"), std::string::npos);
    for (const std::string& name : KnownMaterialNames()) EXPECT_NE(msg.find(name), std::string::npos) << name;
  }
}

TEST(MaterialsTest, MaterialFromModulusIsRubberLike) {
  const Material m = MaterialFromModulus(0.3, "foam");
  EXPECT_EQ(m.name, "foam");
  EXPECT_DOUBLE_EQ(m.youngs_modulus, 0.3e6);
  EXPECT_DOUBLE_EQ(m.poisson_ratio, 0.49);
  EXPECT_GT(m.friction_dynamic, 0.5);
  EXPECT_THROW(MaterialFromModulus(0.0), std::invalid_argument);
  EXPECT_THROW(MaterialFromModulus(-2.0), std::invalid_argument);
}

TEST(MaterialsTest, GentShoreAMatchesTheCsvNotes) {
  // materials.csv notes: "Gent 1958 gives 2.46 MPa" (50A) and "Gent 1.14" (30A); README: never below 0.157 MPa.
  EXPECT_NEAR(GentShoreAToYoungsModulus(50) * 1e-6, 2.46, 0.005);
  EXPECT_NEAR(GentShoreAToYoungsModulus(30) * 1e-6, 1.14, 0.005);
  EXPECT_NEAR(GentShoreAToYoungsModulus(0) * 1e-6, 0.157, 0.0005);
  EXPECT_GT(GentShoreAToYoungsModulus(60), GentShoreAToYoungsModulus(59));
  EXPECT_THROW(GentShoreAToYoungsModulus(100), std::invalid_argument);
  EXPECT_THROW(GentShoreAToYoungsModulus(-1), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
