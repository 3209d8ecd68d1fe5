#pragma once
// DiagramBuilder: add systems, connect ports, export inputs and outputs, then Build().
//
//   DiagramBuilder builder;
//   auto& source = builder.AddSystem<Constant>("source", Eigen::Vector2d(1, 2));
//   auto& gain = builder.AddSystem<Gain>("gain", 2, 3.0);
//   builder.Connect(source.output("y"), gain.input("u"));
//   builder.ExportOutput(gain.output("y"), "y");
//   std::unique_ptr<Diagram> diagram = builder.Build("demo");
//
// Errors throw std::logic_error with the systems, ports, types and sizes involved: a connection between ports of
// different kind, type or size (at Connect), duplicate names, an input neither connected nor exported nor fixed,
// an input connected twice, and algebraic loops (the message lists every system and port on the loop).

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "systems/framework/abstract_value.h"
#include "systems/framework/diagram.h"

namespace palpate {

class DiagramBuilder {
 public:
  DiagramBuilder();
  ~DiagramBuilder();
  DiagramBuilder(const DiagramBuilder&) = delete;
  DiagramBuilder& operator=(const DiagramBuilder&) = delete;

  /// Constructs S(args...), names it, adds it, and returns it.
  template <typename S, typename... Args>
  S& AddSystem(std::string name, Args&&... args) {
    auto system = std::make_unique<S>(std::forward<Args>(args)...);
    S& ref = *system;
    AddOwned(std::unique_ptr<System>(std::move(system)), std::move(name));
    return ref;
  }
  /// Adds an existing system (a block or a built Diagram) under a name.
  template <typename S>
  S& AddSystem(std::unique_ptr<S> system, std::string name) {
    S& ref = *system;
    AddOwned(std::unique_ptr<System>(std::move(system)), std::move(name));
    return ref;
  }

  void Connect(const OutputPort& from, const InputPort& to);
  /// Makes inner an input port of the diagram under name; returns its index.
  int ExportInput(const InputPort& inner, std::string name);
  /// Feeds one more inner input from the diagram's existing input port.
  void ConnectToExportedInput(int diagram_input, const InputPort& inner);
  int ExportOutput(const OutputPort& inner, std::string name);
  /// Gives an input a value fixed in the diagram.
  void FixInput(const InputPort& inner, const Eigen::VectorXd& value);
  void FixInputAbstract(const InputPort& inner, const AbstractValue& value);

  bool IsConnectedOrExported(const InputPort& inner) const;
  /// Validates, compiles the schedule and returns the diagram. The builder is empty afterwards.
  std::unique_ptr<Diagram> Build(std::string name = "diagram");

 private:
  void AddOwned(std::unique_ptr<System> system, std::string name);
  void CheckOwned(const System* system, const char* what) const;
  void CheckInputFree(const InputPort& inner) const;

  std::unique_ptr<Diagram> diagram_;
  std::vector<std::string> exported_input_names_;
  std::vector<std::string> exported_output_names_;
};

}  // namespace palpate
