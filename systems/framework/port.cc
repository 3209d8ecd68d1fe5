#include "systems/framework/port.h"

#include <algorithm>

#include <fmt/format.h>

#include "systems/framework/system.h"

namespace palpate {

std::string PortDescription::Describe() const {
  if (kind == PortKind::kAbstract) return fmt::format("abstract<{}>", type_name);
  if (quantity.empty()) return fmt::format("vector<{}>", size);
  return fmt::format("vector<{}> {}", size, quantity);
}

bool Dependencies::DependsOnInput(int port) const {
  return all_inputs || std::find(inputs.begin(), inputs.end(), port) != inputs.end();
}

const PortDescription& InputPort::description() const { return system->input_description(index); }
const PortDescription& OutputPort::description() const { return system->output_description(index); }
std::string InputPort::FullName() const { return system->PathName() + "." + description().name; }
std::string OutputPort::FullName() const { return system->PathName() + "." + description().name; }

}  // namespace palpate
