#pragma once
// LeafSystem: the base of every block. A block declares, in its constructor, its ports, state, parameters, cache
// entries and events; it implements outputs as calc functions and continuous dynamics in DoCalcTimeDerivatives.
//
//   class Gain : public LeafSystem {
//    public:
//     Gain(int n, double k) {
//       in_ = DeclareVectorInputPort("u", n);
//       DeclareVectorOutputPort("y", n, [this](const LeafContext& c, VectorRef y) {
//         y = k_ * EvalVectorInput(c, in_); }, Dependencies::AllInputs());
//     }
//   };
//
// Events: periodic discrete updates (period, offset) and publishes, per-step updates and publishes (at every
// simulator step), initialization updates, and witness functions (a scalar of the context whose zero crossing in a
// given direction triggers an unrestricted update). Update functions read the current state from the LeafContext
// and write the next state into a State; all updates due at one time see the same current state.

#include <functional>
#include <memory>
#include <string>
#include <typeindex>
#include <vector>

#include <Eigen/Core>

#include "systems/framework/abstract_value.h"
#include "systems/framework/context.h"
#include "systems/framework/crossing_direction.h"
#include "systems/framework/system.h"

namespace palpate {

using VectorRef = Eigen::Ref<Eigen::VectorXd>;

using UpdateFunction = std::function<void(const LeafContext&, State&)>;
using PublishFunction = std::function<void(const LeafContext&)>;

enum class EventTrigger { kPeriodic, kPerStep, kInitialization };
enum class EventAction { kDiscreteUpdate, kPublish, kUnrestrictedUpdate };

struct EventDeclaration {
  EventTrigger trigger = EventTrigger::kPeriodic;
  EventAction action = EventAction::kDiscreteUpdate;
  double period = 0.0;
  double offset = 0.0;
  UpdateFunction update;    // kDiscreteUpdate, kUnrestrictedUpdate
  PublishFunction publish;  // kPublish
};

struct WitnessDeclaration {
  std::string name;
  CrossingDirection direction = CrossingDirection::kEither;
  std::function<double(const LeafContext&)> function;
  UpdateFunction handler;  ///< an unrestricted update: may change continuous state too
};

class LeafSystem : public System {
 public:
  ~LeafSystem() override;
  bool is_diagram() const final { return false; }
  int num_continuous_states() const final { return static_cast<int>(continuous_initial_.size()); }
  int num_discrete_states() const { return static_cast<int>(discrete_initial_.size()); }
  int num_abstract_states() const { return static_cast<int>(abstract_initial_.size()); }
  int num_numeric_parameters() const { return static_cast<int>(parameter_defaults_.size()); }
  int num_cache_entries() const { return static_cast<int>(cache_models_.size()); }

  const Dependencies& output_dependencies(int port) const { return output_deps_.at(port); }
  const Dependencies& derivative_dependencies() const { return derivative_deps_; }
  const std::vector<EventDeclaration>& events() const { return events_; }
  const std::vector<WitnessDeclaration>& witnesses() const { return witnesses_; }
  const std::string& numeric_parameter_name(int i) const { return parameter_names_.at(i); }

  /// xdot = f(context). The framework calls it; blocks override DoCalcTimeDerivatives.
  void CalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const;

 protected:
  LeafSystem();

  // --- Ports ----------------------------------------------------------------------------------------------------
  int DeclareVectorInputPort(std::string name, int size, std::vector<std::string> component_names = {},
                             std::string quantity = {});
  template <typename T>
  int DeclareAbstractInputPort(std::string name);

  int DeclareVectorOutputPort(std::string name, int size,
                              std::function<void(const LeafContext&, VectorRef)> calc,
                              Dependencies deps = Dependencies::All(),
                              std::vector<std::string> component_names = {}, std::string quantity = {});
  /// model is the value the output's storage is made from (its size fixes any vectors inside T).
  template <typename T>
  int DeclareAbstractOutputPort(std::string name, T model, std::function<void(const LeafContext&, T*)> calc,
                                Dependencies deps = Dependencies::All());

  /// Reads an input from inside a calc or update function. Inputs must be connected or fixed (Build checks).
  Eigen::Map<const Eigen::VectorXd> EvalVectorInput(const LeafContext& context, int port) const;
  template <typename T>
  const T& EvalAbstractInput(const LeafContext& context, int port) const;

  // --- State, parameters, caches ----------------------------------------------------------------------------------
  /// Declares the continuous state (once). derivative_deps: what DoCalcTimeDerivatives reads.
  void DeclareContinuousState(const Eigen::VectorXd& initial, Dependencies derivative_deps = Dependencies::All());
  /// Appends to the block's discrete state vector; returns the offset of the appended part.
  int DeclareDiscreteState(const Eigen::VectorXd& initial);
  template <typename T>
  int DeclareAbstractState(T initial);
  int DeclareNumericParameter(std::string name, const Eigen::VectorXd& default_value);
  /// A value computed from the context on demand and kept until the context changes (like an output, but private).
  template <typename T>
  int DeclareCacheEntry(T model, std::function<void(const LeafContext&, T*)> calc);
  template <typename T>
  const T& EvalCacheEntry(const LeafContext& context, int index) const;

  // --- Events ---------------------------------------------------------------------------------------------------
  void DeclarePeriodicDiscreteUpdate(double period, double offset, UpdateFunction update);
  void DeclarePeriodicPublish(double period, double offset, PublishFunction publish);
  void DeclarePerStepDiscreteUpdate(UpdateFunction update);
  void DeclarePerStepPublish(PublishFunction publish);
  /// Runs once in Simulator::Initialize (and HardwareClockExecutor start); may change continuous state too.
  void DeclareInitializationUpdate(UpdateFunction update);
  int DeclareWitness(std::string name, CrossingDirection direction, std::function<double(const LeafContext&)> fn,
                     UpdateFunction handler);

  virtual void DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const;

 private:
  friend class Context;
  friend struct CompiledModel;
  int AddOutput(PortDescription d, Dependencies deps);
  PortDescription VectorPort(const char* direction, std::string name, int size,
                             std::vector<std::string> component_names, std::string quantity) const;
  void CheckDependencies(const Dependencies& deps, const std::string& what) const;
  [[noreturn]] void ThrowBadPort(const char* what, int port) const;

  // Output calc functions, one of the two per output port.
  std::vector<std::function<void(const LeafContext&, VectorRef)>> vector_calcs_;
  std::vector<std::function<void(const LeafContext&, AbstractValue*)>> abstract_calcs_;
  std::vector<std::unique_ptr<AbstractValue>> abstract_output_models_;  // null for vector outputs
  std::vector<Dependencies> output_deps_;

  Eigen::VectorXd continuous_initial_;
  bool has_continuous_state_ = false;
  Dependencies derivative_deps_;
  Eigen::VectorXd discrete_initial_;
  std::vector<std::unique_ptr<AbstractValue>> abstract_initial_;
  std::vector<std::string> parameter_names_;
  std::vector<Eigen::VectorXd> parameter_defaults_;
  std::vector<std::unique_ptr<AbstractValue>> cache_models_;
  std::vector<std::function<void(const LeafContext&, AbstractValue*)>> cache_calcs_;
  std::vector<EventDeclaration> events_;
  std::vector<WitnessDeclaration> witnesses_;
};

// --- Template definitions ------------------------------------------------------------------------------------------

template <typename T>
int LeafSystem::DeclareAbstractInputPort(std::string name) {
  PortDescription d;
  d.name = std::move(name);
  d.kind = PortKind::kAbstract;
  d.type = std::type_index(typeid(T));
  d.type_name = TypeName<T>();
  return AddInputPort(std::move(d));
}

template <typename T>
int LeafSystem::DeclareAbstractOutputPort(std::string name, T model,
                                          std::function<void(const LeafContext&, T*)> calc, Dependencies deps) {
  PortDescription d;
  d.name = std::move(name);
  d.kind = PortKind::kAbstract;
  d.type = std::type_index(typeid(T));
  d.type_name = TypeName<T>();
  const int index = AddOutput(std::move(d), std::move(deps));
  abstract_output_models_[index] = std::make_unique<Value<T>>(std::move(model));
  abstract_calcs_[index] = [calc = std::move(calc)](const LeafContext& c, AbstractValue* out) {
    calc(c, &static_cast<Value<T>*>(out)->mutable_value());
  };
  return index;
}

template <typename T>
const T& LeafSystem::EvalAbstractInput(const LeafContext& context, int port) const {
  const AbstractValue& value = context.EvalAbstractInputValue(port);
  return value.get<T>();
}

template <typename T>
int LeafSystem::DeclareAbstractState(T initial) {
  abstract_initial_.push_back(std::make_unique<Value<T>>(std::move(initial)));
  return static_cast<int>(abstract_initial_.size()) - 1;
}

template <typename T>
int LeafSystem::DeclareCacheEntry(T model, std::function<void(const LeafContext&, T*)> calc) {
  cache_models_.push_back(std::make_unique<Value<T>>(std::move(model)));
  if (!calc) {
    cache_calcs_.emplace_back();  // plain storage (a log, say): never recomputed
  } else {
    cache_calcs_.push_back([calc = std::move(calc)](const LeafContext& c, AbstractValue* out) {
      calc(c, &static_cast<Value<T>*>(out)->mutable_value());
    });
  }
  return static_cast<int>(cache_models_.size()) - 1;
}

template <typename T>
const T& LeafSystem::EvalCacheEntry(const LeafContext& context, int index) const {
  return context.EvalCacheValue(index).get<T>();
}

}  // namespace palpate
