#include "systems/framework/leaf_system.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

LeafSystem::LeafSystem() = default;
LeafSystem::~LeafSystem() = default;

VectorInputPort LeafSystem::DeclareVectorInputPort(std::string name, int size, std::vector<std::string> component_names,
                                                   std::string quantity) {
  const int index =
      AddInputPort(VectorPort("input", std::move(name), size, std::move(component_names), std::move(quantity)));
  return VectorInputPort(this, index, size);
}

PortDescription LeafSystem::VectorPort(const char* direction, std::string name, int size,
                                       std::vector<std::string> component_names, std::string quantity) const {
  if (size < 0)
    throw std::logic_error(fmt::format("{} port '{}' of '{}': negative size {}", direction, name, this->name(), size));
  if (!component_names.empty() && static_cast<int>(component_names.size()) != size)
    throw std::logic_error(fmt::format("{} port '{}' of '{}': {} component names for size {}", direction, name,
                                       this->name(), component_names.size(), size));
  PortDescription d;
  d.name = std::move(name);
  d.kind = PortKind::kVector;
  d.size = size;
  d.component_names = std::move(component_names);
  d.quantity = std::move(quantity);
  return d;
}

int LeafSystem::AddOutput(PortDescription d, Dependencies deps) {
  const std::string port_name = d.name;
  CheckDependencies(deps, "output port '" + port_name + "'");
  const int index = AddOutputPort(std::move(d));
  vector_calcs_.emplace_back();
  abstract_calcs_.emplace_back();
  abstract_output_models_.emplace_back();
  output_deps_.push_back(std::move(deps));
  return index;
}

VectorOutputPort LeafSystem::DeclareVectorOutputPort(std::string name, int size,
                                                     std::function<void(const LeafContext&, VectorRef)> calc,
                                                     Dependencies deps, std::vector<std::string> component_names,
                                                     std::string quantity) {
  if (!calc) throw std::logic_error(fmt::format("output port '{}' of '{}': no calc function", name, this->name()));
  const int index = AddOutput(
      VectorPort("output", std::move(name), size, std::move(component_names), std::move(quantity)), std::move(deps));
  vector_calcs_[index] = std::move(calc);
  return VectorOutputPort(this, index, size);
}

void LeafSystem::CheckDependencies(const Dependencies& deps, const std::string& what) const {
  for (int port : deps.inputs)
    if (port < 0 || port >= num_input_ports())
      throw std::logic_error(
          fmt::format("{} of '{}' depends on input port {}, but the system has {} input ports "
                      "(declare inputs before the outputs that read them)",
                      what, name(), port, num_input_ports()));
}

Eigen::Map<const Eigen::VectorXd> LeafSystem::EvalVectorInput(const LeafContext& context, int port) const {
  if (port < 0 || port >= num_input_ports()) ThrowBadPort("input", port);
  return Eigen::Map<const Eigen::VectorXd>(context.EvalVectorInputData(port), input_description(port).size);
}

void LeafSystem::ThrowBadPort(const char* what, int port) const {
  throw std::out_of_range(fmt::format("system '{}' has no {} port {}", PathName(), what, port));
}

void LeafSystem::DeclareContinuousState(const Eigen::VectorXd& initial, Dependencies derivative_deps) {
  if (has_continuous_state_)
    throw std::logic_error(fmt::format("system '{}' declares its continuous state twice", name()));
  CheckDependencies(derivative_deps, "the derivatives");
  has_continuous_state_ = true;
  continuous_initial_ = initial;
  derivative_deps_ = std::move(derivative_deps);
}

int LeafSystem::DeclareDiscreteState(const Eigen::VectorXd& initial) {
  return AppendDiscreteState(fmt::format("x{}", num_discrete_states()), initial);
}

int LeafSystem::AppendDiscreteState(std::string name, const Eigen::VectorXd& initial) {
  for (const NamedSlice& n : discrete_names_)
    if (n.name == name)
      throw std::logic_error(fmt::format("system '{}' declares discrete state '{}' twice", this->name(), name));
  const int offset = num_discrete_states();
  Eigen::VectorXd grown(offset + initial.size());
  grown << discrete_initial_, initial;
  discrete_initial_ = std::move(grown);
  discrete_names_.push_back({std::move(name), offset, static_cast<int>(initial.size())});
  return offset;
}

std::string LeafSystem::DiscreteStateName(int offset) const {
  for (const NamedSlice& n : discrete_names_)
    if (offset >= n.offset && offset < n.offset + n.size)
      return n.size == 1 ? n.name : fmt::format("{}[{}]", n.name, offset - n.offset);
  return fmt::format("discrete state {}", offset);
}

int LeafSystem::DeclareNumericParameter(std::string name, const Eigen::VectorXd& default_value) {
  parameter_names_.push_back(std::move(name));
  parameter_defaults_.push_back(default_value);
  return num_numeric_parameters() - 1;
}

namespace {
void CheckPeriod(const LeafSystem& s, double period, double offset) {
  if (!(period > 0.0) || !std::isfinite(period) || !(offset >= 0.0) || !std::isfinite(offset))
    throw std::logic_error(
        fmt::format("system '{}': a periodic event needs period > 0 and offset >= 0 (got period "
                    "{}, offset {})",
                    s.name(), period, offset));
}
}  // namespace

void LeafSystem::AddPeriodicEvent(EventAction action, double period, double offset, UpdateFunction update,
                                  PublishFunction publish) {
  CheckPeriod(*this, period, offset);
  events_.push_back({EventTrigger::kPeriodic, action, period, offset, std::move(update), std::move(publish)});
}

void LeafSystem::CalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const {
  DoCalcTimeDerivatives(context, xdot);
}

void LeafSystem::DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const {
  if (num_continuous_states() > 0)
    throw std::logic_error(
        fmt::format("system '{}' declares {} continuous states but does not override "
                    "DoCalcTimeDerivatives",
                    PathName(), num_continuous_states()));
}

}  // namespace palpate
