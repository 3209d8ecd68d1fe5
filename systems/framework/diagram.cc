#include "systems/framework/diagram.h"

#include <stdexcept>

#include <fmt/format.h>

#include "systems/framework/compiled_model.h"

namespace palpate {

Diagram::~Diagram() = default;

int Diagram::num_continuous_states() const { return model_ ? model_->xc_total : 0; }

const System& Diagram::GetSubsystemByName(const std::string& name) const {
  std::string known;
  for (const auto& s : subsystems_) {
    if (s->name() == name) return *s;
    known += (known.empty() ? "" : ", ") + s->name();
  }
  throw std::out_of_range(fmt::format("diagram '{}' has no subsystem '{}'; it has: {}", this->name(), name, known));
}

}  // namespace palpate
