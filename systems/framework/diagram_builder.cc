#include "systems/framework/diagram_builder.h"

#include <stdexcept>

#include <fmt/format.h>

#include "systems/framework/compiled_model.h"

namespace palpate {
namespace {

bool SamePort(const InputPort& a, const InputPort& b) { return a.system == b.system && a.index == b.index; }

std::string Mismatch(const OutputPort& from, const InputPort& to, const char* what) {
  return fmt::format("cannot connect {} ({}) to {} ({}): {}", from.FullName(), from.description().Describe(),
                     to.FullName(), to.description().Describe(), what);
}

}  // namespace

DiagramBuilder::DiagramBuilder() : diagram_(new Diagram()) {}
DiagramBuilder::~DiagramBuilder() = default;

void DiagramBuilder::AddOwned(std::unique_ptr<System> system, std::string name) {
  if (!diagram_) throw std::logic_error("DiagramBuilder: Build() was already called; make a new builder");
  if (!system) throw std::invalid_argument("DiagramBuilder::AddSystem: null system");
  if (name.empty()) name = system->name();
  if (name.empty()) throw std::invalid_argument("DiagramBuilder::AddSystem: every system needs a name");
  if (system->parent() != nullptr)
    throw std::logic_error(fmt::format("system '{}' already belongs to diagram '{}'", name, system->parent()->name()));
  for (const auto& s : diagram_->subsystems_)
    if (s->name() == name)
      throw std::logic_error(fmt::format("duplicate system name '{}': names must be unique within a diagram", name));
  system->name_ = std::move(name);
  diagram_->subsystems_.push_back(std::move(system));
}

void DiagramBuilder::CheckOwned(const System* system, const char* what) const {
  if (!diagram_) throw std::logic_error("DiagramBuilder: Build() was already called; make a new builder");
  for (const auto& s : diagram_->subsystems_)
    if (s.get() == system) return;
  throw std::logic_error(
      fmt::format("{}: system '{}' was not added to this builder", what, system ? system->name() : "(null)"));
}

bool DiagramBuilder::IsConnectedOrExported(const InputPort& inner) const {
  for (const auto& c : diagram_->connections_)
    if (SamePort(c.to, inner)) return true;
  for (const auto& list : diagram_->exported_inputs_)
    for (const auto& p : list)
      if (SamePort(p, inner)) return true;
  for (const auto& f : diagram_->fixed_inputs_)
    if (SamePort(f.port, inner)) return true;
  return false;
}

void DiagramBuilder::CheckInputFree(const InputPort& inner) const {
  if (IsConnectedOrExported(inner))
    throw std::logic_error(
        fmt::format("input {} is already connected, exported or fixed; an input has one source", inner.FullName()));
}

void DiagramBuilder::Connect(const OutputPort& from, const InputPort& to) {
  CheckOwned(from.system, "Connect");
  CheckOwned(to.system, "Connect");
  const PortDescription& a = from.description();
  const PortDescription& b = to.description();
  if (a.kind != b.kind) throw std::logic_error(Mismatch(from, to, "a vector port and an abstract port"));
  if (a.kind == PortKind::kVector) {
    if (a.size != b.size)
      throw std::logic_error(Mismatch(from, to, fmt::format("sizes differ ({} vs {})", a.size, b.size).c_str()));
    if (!a.quantity.empty() && !b.quantity.empty() && a.quantity != b.quantity)
      throw std::logic_error(Mismatch(from, to, "the quantities differ"));
  } else if (a.type != b.type) {
    throw std::logic_error(Mismatch(from, to, "the types differ"));
  }
  CheckInputFree(to);
  diagram_->connections_.push_back({from, to});
}

int DiagramBuilder::ExportInput(const InputPort& inner, std::string name) {
  CheckOwned(inner.system, "ExportInput");
  CheckInputFree(inner);
  for (const auto& n : exported_input_names_)
    if (n == name) throw std::logic_error(fmt::format("duplicate exported input name '{}'", name));
  PortDescription d = inner.description();
  d.name = name;
  diagram_->AddInputPort(std::move(d));
  exported_input_names_.push_back(std::move(name));
  diagram_->exported_inputs_.push_back({inner});
  return static_cast<int>(diagram_->exported_inputs_.size()) - 1;
}

void DiagramBuilder::ConnectToExportedInput(int diagram_input, const InputPort& inner) {
  CheckOwned(inner.system, "ConnectToExportedInput");
  if (diagram_input < 0 || diagram_input >= static_cast<int>(diagram_->exported_inputs_.size()))
    throw std::out_of_range(fmt::format("ConnectToExportedInput: no exported input {}", diagram_input));
  const InputPort& first = diagram_->exported_inputs_[diagram_input].front();
  const PortDescription& a = first.description();
  const PortDescription& b = inner.description();
  if (a.kind != b.kind || a.size != b.size || a.type != b.type)
    throw std::logic_error(fmt::format("cannot feed {} ({}) from exported input '{}' ({})", inner.FullName(),
                                       b.Describe(), exported_input_names_[diagram_input], a.Describe()));
  CheckInputFree(inner);
  diagram_->exported_inputs_[diagram_input].push_back(inner);
}

int DiagramBuilder::ExportOutput(const OutputPort& inner, std::string name) {
  CheckOwned(inner.system, "ExportOutput");
  for (const auto& n : exported_output_names_)
    if (n == name) throw std::logic_error(fmt::format("duplicate exported output name '{}'", name));
  PortDescription d = inner.description();
  d.name = name;
  diagram_->AddOutputPort(std::move(d));
  exported_output_names_.push_back(std::move(name));
  diagram_->exported_outputs_.push_back(inner);
  return static_cast<int>(diagram_->exported_outputs_.size()) - 1;
}

void DiagramBuilder::FixInput(const InputPort& inner, const Eigen::VectorXd& value) {
  CheckOwned(inner.system, "FixInput");
  const PortDescription& d = inner.description();
  if (d.kind != PortKind::kVector || d.size != value.size())
    throw std::logic_error(
        fmt::format("cannot fix input {} ({}) with a vector of size {}", inner.FullName(), d.Describe(), value.size()));
  CheckInputFree(inner);
  diagram_->fixed_inputs_.push_back({inner, std::make_shared<Value<Eigen::VectorXd>>(value)});
}

void DiagramBuilder::FixInputAbstract(const InputPort& inner, const AbstractValue& value) {
  CheckOwned(inner.system, "FixInput");
  const PortDescription& d = inner.description();
  if (d.kind != PortKind::kAbstract || d.type != value.type())
    throw std::logic_error(fmt::format("cannot fix input {} ({}) with a value of type {}", inner.FullName(),
                                       d.Describe(), value.type_name()));
  CheckInputFree(inner);
  diagram_->fixed_inputs_.push_back({inner, std::shared_ptr<const AbstractValue>(value.Clone())});
}

std::unique_ptr<Diagram> DiagramBuilder::Build(std::string name) {
  if (!diagram_) throw std::logic_error("DiagramBuilder: Build() was already called; make a new builder");
  if (diagram_->subsystems_.empty()) throw std::logic_error(fmt::format("diagram '{}' has no systems", name));
  diagram_->name_ = std::move(name);
  // Every input must have a source.
  std::string unconnected;
  for (const auto& s : diagram_->subsystems_)
    for (int p = 0; p < s->num_input_ports(); ++p) {
      const InputPort port{s.get(), p};
      if (!IsConnectedOrExported(port))
        unconnected += fmt::format("\n  input '{}' of system '{}' ({})", port.description().name, s->name(),
                                   port.description().Describe());
    }
  if (!unconnected.empty())
    throw std::logic_error(fmt::format("diagram '{}': these inputs are neither connected, exported nor fixed:{}",
                                       diagram_->name_, unconnected));
  for (const auto& s : diagram_->subsystems_) s->parent_ = diagram_.get();
  try {
    diagram_->model_ = CompiledModel::Compile(*diagram_);
  } catch (...) {
    for (const auto& s : diagram_->subsystems_) s->parent_ = nullptr;
    throw;
  }
  exported_input_names_.clear();
  exported_output_names_.clear();
  return std::move(diagram_);
}

}  // namespace palpate
