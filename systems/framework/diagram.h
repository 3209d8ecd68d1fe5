#pragma once
// Diagram: systems wired together, itself a System (diagrams nest). Made only by DiagramBuilder::Build(), which
// validates it and compiles it into a flat evaluation schedule (compiled_model.h).

#include <memory>
#include <string>
#include <vector>

#include "systems/framework/abstract_value.h"
#include "systems/framework/system.h"

namespace palpate {

struct CompiledModel;

class Diagram final : public System {
 public:
  struct Connection {
    OutputPort from;
    InputPort to;
  };
  struct FixedInput {
    InputPort port;
    std::shared_ptr<const AbstractValue> value;  // vector inputs: Value<Eigen::VectorXd>
  };

  ~Diagram() override;
  bool is_diagram() const final { return true; }
  int num_continuous_states() const final;

  int num_subsystems() const { return static_cast<int>(subsystems_.size()); }
  const System& subsystem(int i) const { return *subsystems_.at(i); }
  /// Throws std::out_of_range listing the subsystems' names if there is none of that name.
  const System& GetSubsystemByName(const std::string& name) const;

  const std::vector<Connection>& connections() const { return connections_; }
  /// For each input port of the diagram, the inner inputs it feeds.
  const std::vector<std::vector<InputPort>>& exported_inputs() const { return exported_inputs_; }
  /// For each output port of the diagram, the inner output it forwards.
  const std::vector<OutputPort>& exported_outputs() const { return exported_outputs_; }
  const std::vector<FixedInput>& fixed_inputs() const { return fixed_inputs_; }

  const CompiledModel& compiled_model() const { return *model_; }
  std::shared_ptr<const CompiledModel> shared_model() const { return model_; }

 private:
  friend class DiagramBuilder;
  Diagram() = default;

  std::vector<std::unique_ptr<System>> subsystems_;
  std::vector<Connection> connections_;
  std::vector<std::vector<InputPort>> exported_inputs_;
  std::vector<OutputPort> exported_outputs_;
  std::vector<FixedInput> fixed_inputs_;
  std::shared_ptr<const CompiledModel> model_;
};

}  // namespace palpate
