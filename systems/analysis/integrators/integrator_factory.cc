// MakeIntegrator and IntegratorNames of integrator.h: the one place that maps names to integrator classes.

#include <stdexcept>

#include "systems/analysis/integrator.h"
#include "systems/analysis/integrators/arkode_dirk_integrator.h"
#include "systems/analysis/integrators/arkode_erk_integrator.h"
#include "systems/analysis/integrators/cvode_integrator.h"
#include "systems/analysis/integrators/fixed_step_integrator.h"

namespace palpate {

const std::vector<std::string>& IntegratorNames() {
  static const std::vector<std::string> names = {"cvode-bdf",   "cvode-adams", "arkode-erk", "arkode-erk3",
                                                 "arkode-dirk", "euler",       "rk4"};
  return names;
}

std::unique_ptr<Integrator> MakeIntegrator(const std::string& name) {
  if (name == "cvode-bdf") return std::make_unique<CvodeIntegrator>(CvodeIntegrator::Method::kBdf);
  if (name == "cvode-adams") return std::make_unique<CvodeIntegrator>(CvodeIntegrator::Method::kAdams);
  if (name == "arkode-erk")
    return std::make_unique<ArkodeErkIntegrator>(ArkodeErkIntegrator::Tableau::kDormandPrince54);
  if (name == "arkode-erk3")
    return std::make_unique<ArkodeErkIntegrator>(ArkodeErkIntegrator::Tableau::kBogackiShampine32);
  if (name == "arkode-dirk") return std::make_unique<ArkodeDirkIntegrator>();
  if (name == "euler") return std::make_unique<FixedStepIntegrator>(FixedStepIntegrator::Method::kEuler);
  if (name == "rk4") return std::make_unique<FixedStepIntegrator>(FixedStepIntegrator::Method::kRk4);
  std::string known;
  for (const std::string& n : IntegratorNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("MakeIntegrator: unknown integrator name \"" + name + "\"; known names: " + known);
}

}  // namespace palpate
