#pragma once
// Context: everything that changes while a system runs (time, continuous, discrete and abstract state, numeric
// parameters, fixed input values, output and cache storage). Created by System::CreateDefaultContext() for a root
// system (a Diagram or a lone LeafSystem). Two contexts of one system are independent.
//
// Invalidation is coarse and cheap: every mutable access bumps the context's stamp; an output or cache entry is
// recomputed when its stamp is older. Outputs are computed in the flat order compiled at Build() (each output's
// upstream list), so an evaluation computes each needed output once, with no recursion and no heap allocation.
//
// LeafContext is the view one block's calc and update functions receive; State is the next-state view an event
// update writes into.
//
// Guards: while an output is computed the context knows which one (a preallocated stack, no heap). An output that
// reads an input, or the block's discrete or abstract state, its Dependencies leave out throws std::logic_error
// naming the output and what it read; so does a derivative function that reads an input outside its derivative
// dependencies. An output that is needed again while it is still being computed (a loop Build() could not see)
// throws naming the cycle, instead of recursing until the stack overflows.

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "systems/framework/abstract_value.h"
#include "systems/framework/event_status.h"
#include "systems/framework/state_slot.h"

namespace palpate {

class Context;
class LeafSystem;
class System;
struct CompiledModel;

/// A reference to one declared event of one leaf, as listed in a compiled model's event tables.
struct EventRef {
  int leaf = -1;
  int event = -1;
};

/// The view of the context that one block's functions see.
class LeafContext {
 public:
  double time() const;
  Eigen::Map<const Eigen::VectorXd> continuous_state() const;
  Eigen::Map<const Eigen::VectorXd> discrete_state() const;
  template <typename T>
  const T& abstract_state(int index) const {
    return abstract_state_value(index).get<T>();
  }
  template <typename T>
  const T& abstract_state(const AbstractStateSlot<T>& slot) const {
    return abstract_state_value(slot.index()).template get<T>();
  }
  const AbstractValue& abstract_state_value(int index) const;
  Eigen::Map<const Eigen::VectorXd> numeric_parameter(int index) const;
  const LeafSystem& system() const;
  /// The root context this view belongs to.
  const Context& root() const { return *root_; }

  // For LeafSystem's Eval helpers.
  const double* EvalVectorInputData(int port) const;
  const AbstractValue& EvalAbstractInputValue(int port) const;
  const AbstractValue& EvalCacheValue(int index) const;

 private:
  friend class Context;
  Context* root_ = nullptr;
  int leaf_ = -1;
};

/// The next state of one block during an event. Discrete updates may write discrete and abstract state; unrestricted
/// updates (witness handlers, initialization) the continuous state too.
class State {
 public:
  /// Throws std::logic_error (naming the block) inside a discrete update, which may not change continuous state.
  Eigen::Map<Eigen::VectorXd> continuous();
  Eigen::Map<Eigen::VectorXd> discrete();
  AbstractValue& abstract_value(int index);
  template <typename T>
  T& abstract(int index) {
    return abstract_value(index).get_mutable<T>();
  }
  template <typename T>
  T& abstract(const AbstractStateSlot<T>& slot) {
    return abstract_value(slot.index()).template get_mutable<T>();
  }

 private:
  friend class Context;
  Context* root_ = nullptr;
  int leaf_ = -1;
  bool unrestricted_ = false;
};

class Context {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  const System& system() const;
  const CompiledModel& model() const { return *model_; }

  // --- Time and the whole state ------------------------------------------------------------------------------------
  double time() const { return time_; }
  void SetTime(double t);
  /// The diagram's continuous state: one contiguous vector (each leaf owns a slice), worked on in place by the
  /// integrator.
  const Eigen::VectorXd& continuous_state() const { return xc_; }
  Eigen::VectorXd& get_mutable_continuous_state();
  const Eigen::VectorXd& discrete_state() const { return xd_; }
  Eigen::VectorXd& get_mutable_discrete_state();
  /// Marks everything computed from this context stale (after writing state through a pointer the context does not
  /// see, e.g. the integrator's).
  void Invalidate() { ++stamp_; }
  /// For integrators: evaluate everything at time t and continuous state x (x.size() doubles, not copied) until
  /// ReleaseContinuousStateView(). The context's own continuous state is not touched.
  void SetTimeAndContinuousStateView(double t, const double* x) {
    time_ = t;
    xc_view_ = x;
    ++stamp_;
  }
  void ReleaseContinuousStateView() {
    xc_view_ = xc_.data();
    ++stamp_;
  }
  std::uint64_t stamp() const { return stamp_; }

  // --- One block's state and parameters ----------------------------------------------------------------------------
  /// Throws std::invalid_argument if leaf is not a leaf of this context's system.
  Eigen::Map<Eigen::VectorXd> get_mutable_continuous_state(const System& leaf);
  Eigen::Map<const Eigen::VectorXd> continuous_state(const System& leaf) const;
  Eigen::Map<Eigen::VectorXd> get_mutable_discrete_state(const System& leaf);
  Eigen::Map<const Eigen::VectorXd> discrete_state(const System& leaf) const;
  AbstractValue& get_mutable_abstract_state(const System& leaf, int index);
  template <typename T>
  T& get_mutable_abstract_state(const System& leaf, int index) {
    return get_mutable_abstract_state(leaf, index).get_mutable<T>();
  }
  void SetNumericParameter(const System& leaf, int index, const Eigen::VectorXd& value);
  const LeafContext& leaf_context(const System& leaf) const;
  int leaf_index(const System& leaf) const;
  /// Mutable storage that belongs to a block but is not state (logs). Not invalidated by anything.
  AbstractValue& mutable_cache_value(int leaf, int index) const;

  // --- Inputs of the root system -----------------------------------------------------------------------------------
  /// Gives the root system's input port a fixed value. Throws naming the port if the kind, type or size differ.
  void FixInputPort(int index, const Eigen::VectorXd& value);
  void FixInputPortAbstract(int index, const AbstractValue& value);
  template <typename T, typename = std::enable_if_t<!std::is_base_of_v<Eigen::EigenBase<T>, T>>>
  void FixInputPort(int index, const T& value) {
    FixInputPortAbstract(index, Value<T>(value));
  }

  // --- Evaluation (also what simulators and executors call) ---------------------------------------------------------
  /// Output port `index` of the root system.
  Eigen::Map<const Eigen::VectorXd> EvalVectorOutput(int index) const;
  const AbstractValue& EvalAbstractOutput(int index) const;
  template <typename T>
  const T& EvalOutput(int index) const {
    return EvalAbstractOutput(index).get<T>();
  }
  /// xdot of the whole continuous state (size num_continuous_states()).
  void CalcTimeDerivatives(Eigen::Ref<Eigen::VectorXd> xdot) const;
  /// One value per witness of the compiled model, in its order.
  void CalcWitnesses(double* values) const;

  /// Runs the update events among refs (each leaf's updates read the current state; then all next states are
  /// committed together). Publish events among refs are ignored here. Returns true if anything the derivatives
  /// read (or the continuous state) changed, i.e. a continuous integrator must restart.
  /// status: receives the most severe of the events' statuses (each naming its system). Without it, a failed
  /// event throws std::runtime_error with the system's path and the event's message, and a termination is ignored.
  bool RunUpdates(const EventRef* refs, int n, EventStatus* status = nullptr);
  /// Runs the publish events among refs (status as for RunUpdates).
  void RunPublishes(const EventRef* refs, int n, EventStatus* status = nullptr) const;
  /// Runs witness handlers (unrestricted updates) for the witnesses with these indices (into the model's table).
  void RunWitnessHandlers(const int* witness_indices, int n, EventStatus* status = nullptr);
  /// Runs every initialization update, then returns.
  void RunInitializationEvents(EventStatus* status = nullptr);

  // Framework internals (used by LeafContext).
  const double* EvalLeafVectorInput(int leaf, int port) const;
  const AbstractValue& EvalLeafAbstractInput(int leaf, int port) const;
  const AbstractValue& EvalLeafCache(int leaf, int index) const;
  double* vector_output_data(int global_output) const;

 private:
  friend class System;
  friend class LeafContext;
  friend class State;
  explicit Context(std::shared_ptr<const CompiledModel> model);
  void EnsureOutput(int global_output) const;
  void ComputeOutput(int global_output) const;
  // The guards (see the top of this file).
  void CheckInputRead(int leaf, int port) const;
  void CheckStateRead(int leaf, const char* what) const;
  [[noreturn]] void ThrowReentry(int global_output) const;
  void Report(EventStatus s, int leaf, EventStatus* status) const;
  const void* InputSourceData(int leaf, int port, bool abstract) const;
  void BeginUpdate(int leaf, bool unrestricted);
  void CommitTouched();
  [[noreturn]] void ThrowNotALeaf(const System& s) const;

  std::shared_ptr<const CompiledModel> model_;
  double time_ = 0.0;
  std::uint64_t stamp_ = 1;
  Eigen::VectorXd xc_, xd_;
  const double* xc_view_ = nullptr;  // what leaves read as continuous state: xc_ or an integrator's vector
  std::vector<std::unique_ptr<AbstractValue>> xa_;
  std::vector<Eigen::VectorXd> params_;
  std::vector<std::unique_ptr<AbstractValue>> root_inputs_;

  // Output and cache storage: mutable, it is computed from a const context.
  mutable Eigen::VectorXd vector_outputs_;
  mutable std::vector<std::unique_ptr<AbstractValue>> abstract_outputs_;
  mutable std::vector<std::uint64_t> output_stamps_;
  mutable std::vector<std::unique_ptr<AbstractValue>> caches_;
  mutable std::vector<std::uint64_t> cache_stamps_;

  // What is being evaluated, innermost last: an output (output >= 0) or a leaf's derivatives (output < 0).
  struct EvalFrame {
    int output = -1;
    int leaf = -1;
    int wants = -1;  // the output it asked for last (an input's source), for the cycle in a re-entry message
  };
  friend class EvalScope;
  mutable std::vector<EvalFrame> eval_stack_;  // sized once: every output at most once, plus the derivatives
  mutable int eval_depth_ = 0;
  mutable std::vector<char> computing_;  // per global output

  std::vector<LeafContext> leaf_contexts_;
  std::vector<State> leaf_states_;
  // Next-state buffers for events, and which leaves the current event set touched.
  Eigen::VectorXd xc_next_, xd_next_;
  std::vector<std::unique_ptr<AbstractValue>> xa_next_;
  std::vector<std::uint64_t> touched_epoch_;
  std::vector<int> touched_;
  std::uint64_t epoch_ = 0;
  std::vector<EventRef> scratch_refs_;
};

}  // namespace palpate
