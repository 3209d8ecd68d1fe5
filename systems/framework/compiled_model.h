#pragma once
// The flat form of a root system, compiled once (Diagram: at Build(); a lone LeafSystem: at CreateDefaultContext()).
// Internal to the framework, simulators and executors: users do not need it.
//
// Every leaf of the (possibly nested) diagram gets a slot with the offsets of its slices of the contiguous state
// vectors, and every leaf input is resolved to the leaf output (or root input, or fixed value) it reads. Outputs
// are numbered globally and topologically sorted by direct feedthrough; each output carries its upstream list (in
// that order, itself last), so an evaluation walks a flat list, never a recursion.

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "systems/framework/abstract_value.h"
#include "systems/framework/context.h"

namespace palpate {

class LeafSystem;
class System;

struct LeafSlot {
  const LeafSystem* system = nullptr;
  std::string path;  ///< "diagram/sub/leaf"
  int xc_offset = 0, xc_size = 0;
  int xd_offset = 0, xd_size = 0;
  int xa_offset = 0, xa_size = 0;
  int param_offset = 0, param_count = 0;
  int cache_offset = 0, cache_count = 0;
  int input_offset = 0, output_offset = 0;
  /// Its discrete updates change something the derivatives or witnesses read: the integrator must restart.
  bool update_restarts_integrator = false;
};

struct InputSource {
  enum class Kind { kOutput, kRootInput, kFixed };
  Kind kind = Kind::kRootInput;
  int index = -1;  ///< global output, root input port, or fixed-value index
};

struct WitnessRef {
  int leaf = -1;
  int witness = -1;
};

struct CompiledModel {
  const System* root = nullptr;
  std::vector<LeafSlot> leaves;
  std::unordered_map<const System*, int> leaf_index;

  // Per global output.
  std::vector<int> output_leaf, output_port;
  std::vector<int> vector_output_offset;  ///< -1 for abstract outputs
  int vector_output_total = 0;
  std::vector<std::vector<int>> output_prereqs;  ///< upstream outputs in evaluation order, itself last
  std::vector<int> topological_order;

  // Per global input.
  std::vector<InputSource> input_source;

  // The root's ports.
  std::vector<int> root_output_source;                       ///< global output of each root output port
  std::vector<std::unique_ptr<AbstractValue>> fixed_values;  ///< builder-fixed inputs (vectors as Value<VectorXd>)

  // Event tables.
  std::vector<EventRef> periodic_events, per_step_events, initialization_events;
  std::vector<WitnessRef> witnesses;

  int xc_total = 0, xd_total = 0, xa_total = 0, param_total = 0, cache_total = 0, input_total = 0;

  /// Throws std::logic_error naming systems and ports on an algebraic loop or an unresolvable input.
  static std::shared_ptr<const CompiledModel> Compile(const System& root);
};

}  // namespace palpate
