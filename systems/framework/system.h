#pragma once
// System: the base of every block (LeafSystem) and of every Diagram. A System is const while it runs: everything
// that changes (time, state, parameters, fixed inputs, caches, logs) lives in its Context, so one diagram serves two
// simulators, or a simulator and a hardware executor, at once.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "systems/framework/port.h"

namespace palpate {

class Context;
class Diagram;

class System {
 public:
  System(const System&) = delete;
  System& operator=(const System&) = delete;
  virtual ~System();

  const std::string& name() const { return name_; }
  /// Names must be unique among the systems of one diagram (DiagramBuilder checks).
  void set_name(std::string name);
  /// "outer/inner/name": the path through the diagrams that contain this system.
  std::string PathName() const;

  int num_input_ports() const { return static_cast<int>(inputs_.size()); }
  int num_output_ports() const { return static_cast<int>(outputs_.size()); }
  InputPort input(int index) const;
  /// Throws std::out_of_range naming the system and listing its input ports if there is no such port.
  InputPort input(const std::string& name) const;
  OutputPort output(int index) const;
  OutputPort output(const std::string& name) const;
  const PortDescription& input_description(int index) const;
  const PortDescription& output_description(int index) const;

  virtual bool is_diagram() const = 0;
  /// Size of the continuous state of this system (of all its leaves, for a diagram).
  virtual int num_continuous_states() const = 0;

  /// A context for this system as the root of a simulation: state at defaults, time 0. Allocates (call once).
  std::unique_ptr<Context> CreateDefaultContext() const;

  /// This system (and, for a diagram, everything inside it) as a Graphviz DOT graph; nested diagrams are clusters.
  std::string GetGraphvizString() const;

  const Diagram* parent() const { return parent_; }

 protected:
  System() = default;
  int AddInputPort(PortDescription description);
  int AddOutputPort(PortDescription description);

 private:
  friend class Diagram;
  friend class DiagramBuilder;
  [[noreturn]] void ThrowNoSuchPort(const char* direction, const std::string& port_name) const;

  std::string name_;
  std::vector<PortDescription> inputs_;
  std::vector<PortDescription> outputs_;
  const Diagram* parent_ = nullptr;
};

}  // namespace palpate
