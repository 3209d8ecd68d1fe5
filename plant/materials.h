#pragma once
// The object materials of the seed paper (Su et al. 2012, Section III: an aluminium plate and four one-inch rubber
// samples) and the durometer-to-modulus relation used to place them. The sources of the mechanical and thermal
// numbers are cited in materials.cc, one material each.

#include <string>
#include <string_view>
#include <vector>

namespace palpate {

/// Mechanical and thermal properties of an object material (SI units).
struct Material {
  std::string name;
  double youngs_modulus = 0.0;        ///< E (Pa)
  double poisson_ratio = 0.49;        ///< nu; the foundation is E / ((1 - nu^2) h_eff) (see CompliantObject)
  double friction_static = 1.0;       ///< against the BioTac's silicone skin
  double friction_dynamic = 0.8;      ///< the sliding limit of the skin friction model
  double loss_factor = 0.1;           ///< tan(delta), the ratio of loss to storage modulus
  double thermal_conductivity = 0.2;  ///< k (W / m K)
  double density = 1100.0;            ///< rho (kg / m^3)
  double specific_heat = 1800.0;      ///< c (J / kg K)

  /// Thermal effusivity sqrt(k rho c) (W s^0.5 / m^2 K): what a warm finger feels on first touch.
  double effusivity() const;
};

/// The five materials of the seed paper, in order from hardest to softest.
const std::vector<Material>& PaperMaterials();

/// Names of PaperMaterials(): aluminum, neoprene_50a, polyurethane_30a, polyurethane_50oo, polyurethane_30oo.
std::vector<std::string> KnownMaterialNames();

/// Looks a material up by name; throws std::invalid_argument listing the known names if there is none.
const Material& MaterialByName(std::string_view name);

/// A rubber-like material known only by its Young's modulus (MPa): nu 0.49, friction 1.0 / 0.8, loss factor 0.1,
/// polyurethane thermal properties. Throws std::invalid_argument unless E_MPa > 0.
Material MaterialFromModulus(double E_MPa, std::string name = "custom");

/// Gent (1958): Young's modulus (Pa) of a rubber of Shore A hardness S,
/// E[MPa] = 0.0981 (56 + 7.62336 S) / (0.137505 (254 - 2.54 S)). Never below 0.157 MPa, so it does not apply to
/// Shore 00 samples. Throws std::invalid_argument outside 0 <= S < 100.
double GentShoreAToYoungsModulus(double shore_a);

}  // namespace palpate
