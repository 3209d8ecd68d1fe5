#pragma once
// LeafSystem: the base of every block. A block declares, in its constructor, its ports, state, parameters, cache
// entries and events; it implements outputs as calc functions and continuous dynamics in DoCalcTimeDerivatives.
//
//   class Gain : public LeafSystem {
//    public:
//     Gain(int n, double k) : k_(k) {
//       u_ = DeclareVectorInputPort("u", n);
//       y_ = DeclareVectorOutputPort("y", n, [this](const LeafContext& c, VectorRef y) {
//         y = k_ * EvalVectorInput(c, u_); }, Dependencies::AllInputs());
//     }
//     const VectorInputPort& u_port() const { return u_; }
//     const VectorOutputPort& y_port() const { return y_; }
//    private:
//     double k_;
//     VectorInputPort u_;
//     VectorOutputPort y_;
//   };
//
// Declare*Port returns a typed port handle (port.h) that the block keeps and exposes through accessors, so diagrams
// connect blocks as builder.Connect(gain.y_port(), sink.u_port()). Declare*State returns a named slot (state_slot.h)
// instead of an offset. What an output reads is checked against its declared Dependencies when it runs: reading an
// input it did not declare throws naming both (such an output hides direct feedthrough from Build()'s loop check),
// and an output re-entered while it is being computed throws naming the cycle.
//
// Events: periodic discrete updates (period, offset) and publishes, per-step updates and publishes (at every
// simulator step), initialization updates, and witness functions (a scalar of the context whose zero crossing in a
// given direction triggers an unrestricted update). Update functions read the current state from the LeafContext
// and write the next state into a State; all updates due at one time see the same current state.

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <typeindex>
#include <vector>

#include <Eigen/Core>

#include "systems/framework/abstract_value.h"
#include "systems/framework/context.h"
#include "systems/framework/crossing_direction.h"
#include "systems/framework/event_status.h"
#include "systems/framework/state_slot.h"
#include "systems/framework/system.h"

namespace palpate {

using VectorRef = Eigen::Ref<Eigen::VectorXd>;

/// An update returns its status (event_status.h). Declare* also take functions that return void: they succeed.
using UpdateFunction = std::function<EventStatus(const LeafContext&, State&)>;
using PublishFunction = std::function<EventStatus(const LeafContext&)>;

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
  VectorInputPort DeclareVectorInputPort(std::string name, int size, std::vector<std::string> component_names = {},
                                         std::string quantity = {});
  template <typename T>
  AbstractInputPort<T> DeclareAbstractInputPort(std::string name);

  VectorOutputPort DeclareVectorOutputPort(std::string name, int size,
                                           std::function<void(const LeafContext&, VectorRef)> calc,
                                           Dependencies deps = Dependencies::All(),
                                           std::vector<std::string> component_names = {}, std::string quantity = {});
  /// model is the value the output's storage is made from (its size fixes any vectors inside T).
  template <typename T>
  AbstractOutputPort<T> DeclareAbstractOutputPort(std::string name, T model,
                                                  std::function<void(const LeafContext&, T*)> calc,
                                                  Dependencies deps = Dependencies::All());

  /// Reads an input from inside a calc or update function. Inputs must be connected or fixed (Build checks).
  Eigen::Map<const Eigen::VectorXd> EvalVectorInput(const LeafContext& context, int port) const;
  template <typename T>
  const T& EvalAbstractInput(const LeafContext& context, int port) const;
  /// The value of an abstract input, its type taken from the port handle.
  template <typename T>
  const T& EvalInput(const LeafContext& context, const AbstractInputPort<T>& port) const {
    return EvalAbstractInput<T>(context, port.index);
  }

  // --- State, parameters, caches ----------------------------------------------------------------------------------
  /// Declares the continuous state (once). derivative_deps: what DoCalcTimeDerivatives reads.
  void DeclareContinuousState(const Eigen::VectorXd& initial, Dependencies derivative_deps = Dependencies::All());
  /// Appends to the block's discrete state vector; returns the offset of the appended part. Prefer the named
  /// overloads below, which return a slot.
  int DeclareDiscreteState(const Eigen::VectorXd& initial);
  /// Appends a named slice of N doubles to the discrete state vector (N fixed, or Eigen::Dynamic).
  template <int N>
  DiscreteStateSlot<N> DeclareDiscreteState(std::string name, const Eigen::Matrix<double, N, 1>& initial) {
    // Converted here, so that the call names the non-template AppendDiscreteState (a temporary for a fixed N).
    const int offset = AppendDiscreteState(std::move(name), static_cast<const Eigen::VectorXd&>(initial));
    return DiscreteStateSlot<N>(offset, static_cast<int>(initial.size()));
  }
  /// Appends one named double.
  DiscreteStateSlot<1> DeclareDiscreteState(std::string name, double initial) {
    return DiscreteStateSlot<1>(AppendDiscreteState(std::move(name), Eigen::VectorXd::Constant(1, initial)), 1);
  }
  /// The name of the discrete state element at offset ("tau[3]"), for messages.
  std::string DiscreteStateName(int offset) const;
  template <typename T>
  AbstractStateSlot<T> DeclareAbstractState(T initial);
  int DeclareNumericParameter(std::string name, const Eigen::VectorXd& default_value);
  /// A value computed from the context on demand and kept until the context changes (like an output, but private).
  template <typename T>
  int DeclareCacheEntry(T model, std::function<void(const LeafContext&, T*)> calc);
  template <typename T>
  const T& EvalCacheEntry(const LeafContext& context, int index) const;

  // --- Events ---------------------------------------------------------------------------------------------------
  // Each takes a function that returns an EventStatus, or void (then it always succeeds).
  template <typename F>
  void DeclarePeriodicDiscreteUpdate(double period, double offset, F update) {
    AddPeriodicEvent(EventAction::kDiscreteUpdate, period, offset, WrapUpdate(std::move(update)), {});
  }
  template <typename F>
  void DeclarePeriodicPublish(double period, double offset, F publish) {
    AddPeriodicEvent(EventAction::kPublish, period, offset, {}, WrapPublish(std::move(publish)));
  }
  template <typename F>
  void DeclarePerStepDiscreteUpdate(F update) {
    events_.push_back({EventTrigger::kPerStep, EventAction::kDiscreteUpdate, 0, 0, WrapUpdate(std::move(update)), {}});
  }
  template <typename F>
  void DeclarePerStepPublish(F publish) {
    events_.push_back({EventTrigger::kPerStep, EventAction::kPublish, 0, 0, {}, WrapPublish(std::move(publish))});
  }
  /// Runs once in Simulator::Initialize (and HardwareClockExecutor start); may change continuous state too.
  template <typename F>
  void DeclareInitializationUpdate(F update) {
    events_.push_back(
        {EventTrigger::kInitialization, EventAction::kUnrestrictedUpdate, 0, 0, WrapUpdate(std::move(update)), {}});
  }
  /// handler may be nullptr (the crossing only stops the step there).
  template <typename F>
  int DeclareWitness(std::string name, CrossingDirection direction, std::function<double(const LeafContext&)> fn,
                     F handler) {
    UpdateFunction h;
    if constexpr (!std::is_same_v<F, std::nullptr_t>) h = WrapUpdate(std::move(handler));
    witnesses_.push_back({std::move(name), direction, std::move(fn), std::move(h)});
    return static_cast<int>(witnesses_.size()) - 1;
  }

  virtual void DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const;

 private:
  friend class Context;
  friend struct CompiledModel;
  int AddOutput(PortDescription d, Dependencies deps);
  int AppendDiscreteState(std::string name, const Eigen::VectorXd& initial);
  void AddPeriodicEvent(EventAction action, double period, double offset, UpdateFunction update,
                        PublishFunction publish);
  // Wraps a function returning void or EventStatus into the stored form.
  template <typename F>
  static UpdateFunction WrapUpdate(F f) {
    if constexpr (std::is_void_v<std::invoke_result_t<F&, const LeafContext&, State&>>) {
      return [f = std::move(f)](const LeafContext& c, State& s) {
        f(c, s);
        return EventStatus::Succeeded();
      };
    } else {
      return UpdateFunction(std::move(f));
    }
  }
  template <typename F>
  static PublishFunction WrapPublish(F f) {
    if constexpr (std::is_void_v<std::invoke_result_t<F&, const LeafContext&>>) {
      return [f = std::move(f)](const LeafContext& c) {
        f(c);
        return EventStatus::Succeeded();
      };
    } else {
      return PublishFunction(std::move(f));
    }
  }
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
  struct NamedSlice {
    std::string name;
    int offset = 0, size = 0;
  };
  std::vector<NamedSlice> discrete_names_;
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
AbstractInputPort<T> LeafSystem::DeclareAbstractInputPort(std::string name) {
  PortDescription d;
  d.name = std::move(name);
  d.kind = PortKind::kAbstract;
  d.type = std::type_index(typeid(T));
  d.type_name = TypeName<T>();
  return AbstractInputPort<T>(this, AddInputPort(std::move(d)));
}

template <typename T>
AbstractOutputPort<T> LeafSystem::DeclareAbstractOutputPort(std::string name, T model,
                                                            std::function<void(const LeafContext&, T*)> calc,
                                                            Dependencies deps) {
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
  return AbstractOutputPort<T>(this, index);
}

template <typename T>
const T& LeafSystem::EvalAbstractInput(const LeafContext& context, int port) const {
  const AbstractValue& value = context.EvalAbstractInputValue(port);
  return value.get<T>();
}

template <typename T>
AbstractStateSlot<T> LeafSystem::DeclareAbstractState(T initial) {
  abstract_initial_.push_back(std::make_unique<Value<T>>(std::move(initial)));
  return AbstractStateSlot<T>(static_cast<int>(abstract_initial_.size()) - 1);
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
