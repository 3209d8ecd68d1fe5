#include "plant/materials.h"

#include <cmath>
#include <stdexcept>

namespace palpate {

double Material::effusivity() const { return std::sqrt(thermal_conductivity * density * specific_heat); }

namespace {

// Mechanical numbers: a suggested Young's modulus within the range that datasheets and the durometer relations give
// (Gent 1958 and BS 903 for Shore A; Shore 00 has no standard relation, so the 00 samples' moduli are estimates),
// Poisson's ratio, static and dynamic friction against silicone skin and the middle of the loss factor's range.
// Thermal numbers are handbook values:
//  - aluminium plate (6061-T6 class): k 167-237 W/mK, take 200; rho 2700; c 900 -> effusivity ~2.2e4.
//  - neoprene (polychloroprene) rubber: k 0.19-0.25, take 0.21; rho 1230; c 2100 -> ~740.
//  - cast polyurethane elastomers (Shore A and 00 grades): k 0.15-0.25, take 0.20 (30A), 0.18 (soft 00 gels);
//    rho 1100 / 1050; c 1800 / 1900 -> ~630 / ~600.
std::vector<Material> MakePaperMaterials() {
  std::vector<Material> m;
  // aluminum: E 68900 MPa, nu 0.33, mu 0.7 / 0.6, tan delta 0.0001.
  m.push_back({"aluminum", 68900e6, 0.33, 0.7, 0.6, 1e-4, 200.0, 2700.0, 900.0});
  // neoprene_50a: E 2.5 MPa (2.2-3.4), nu 0.49, mu 1.0 / 0.8, tan delta 0.08-0.20 -> 0.14.
  m.push_back({"neoprene_50a", 2.5e6, 0.49, 1.0, 0.8, 0.14, 0.21, 1230.0, 2100.0});
  // polyurethane_30a: E 0.9 MPa (0.7-1.5), nu 0.49, mu 1.0 / 0.8, tan delta 0.05-0.20 -> 0.12.
  m.push_back({"polyurethane_30a", 0.9e6, 0.49, 1.0, 0.8, 0.12, 0.20, 1100.0, 1800.0});
  // polyurethane_50oo: E 0.15 MPa (0.14-0.24), nu 0.49, mu 1.0 / 0.8, tan delta 0.05-0.20 -> 0.12.
  m.push_back({"polyurethane_50oo", 0.15e6, 0.49, 1.0, 0.8, 0.12, 0.18, 1050.0, 1900.0});
  // polyurethane_30oo: E 0.08 MPa (0.035-0.12), nu 0.49, mu 1.0 / 0.8, tan delta 0.05-0.20 -> 0.12.
  m.push_back({"polyurethane_30oo", 0.08e6, 0.49, 1.0, 0.8, 0.12, 0.18, 1050.0, 1900.0});
  return m;
}

}  // namespace

const std::vector<Material>& PaperMaterials() {
  static const std::vector<Material> materials = MakePaperMaterials();
  return materials;
}

std::vector<std::string> KnownMaterialNames() {
  std::vector<std::string> names;
  for (const Material& m : PaperMaterials()) names.push_back(m.name);
  return names;
}

const Material& MaterialByName(std::string_view name) {
  for (const Material& m : PaperMaterials()) {
    if (m.name == name) return m;
  }
  std::string known;
  for (const Material& m : PaperMaterials()) known += (known.empty() ? "" : ", ") + m.name;
  throw std::invalid_argument("MaterialByName: unknown material '" + std::string(name) +
                              "'; known materials: " + known + " (or give a modulus with MaterialFromModulus)");
}

Material MaterialFromModulus(double E_MPa, std::string name) {
  if (!(E_MPa > 0.0) || !std::isfinite(E_MPa)) {
    throw std::invalid_argument("MaterialFromModulus: E_MPa must be a positive finite modulus in MPa, got " +
                                std::to_string(E_MPa));
  }
  Material m{std::move(name), E_MPa * 1e6, 0.49, 1.0, 0.8, 0.1, 0.20, 1100.0, 1800.0};
  return m;
}

double GentShoreAToYoungsModulus(double shore_a) {
  if (!(shore_a >= 0.0 && shore_a < 100.0)) {
    throw std::invalid_argument("GentShoreAToYoungsModulus: Shore A hardness must lie in [0, 100), got " +
                                std::to_string(shore_a));
  }
  const double E_MPa = 0.0981 * (56.0 + 7.62336 * shore_a) / (0.137505 * (254.0 - 2.54 * shore_a));
  return E_MPa * 1e6;
}

}  // namespace palpate
