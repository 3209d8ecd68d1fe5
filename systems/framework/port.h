#pragma once
// Port descriptions and handles. A port is typed: a vector port has a fixed size (and optionally component names
// and a quantity such as "joint_torque" that must match at connection); an abstract port carries one C++ type.

#include <string>
#include <typeindex>
#include <vector>

namespace palpate {

class System;

enum class PortKind { kVector, kAbstract };

struct PortDescription {
  std::string name;
  PortKind kind = PortKind::kVector;
  int size = 0;                              ///< vector ports: the number of elements
  std::vector<std::string> component_names;  ///< vector ports, optional: one name per element
  std::string quantity;                      ///< optional physical meaning ("joint_torque"); must match if both set
  std::type_index type = std::type_index(typeid(void));  ///< abstract ports: the carried type
  std::string type_name;                                 ///< abstract ports: readable type name

  /// "vector<7> joint_torque" or "abstract<palpate::BioTacFrame>", for messages.
  std::string Describe() const;
};

/// What an output (or a block's derivatives) depends on. Used to find algebraic loops (direct feedthrough) and to
/// decide whether a discrete update must restart the integrator (does it reach anything the derivatives read?).
struct Dependencies {
  bool all_inputs = true;      ///< depends on every input port (direct feedthrough of all)
  std::vector<int> inputs;     ///< else: these input ports only
  bool discrete_state = true;  ///< depends on the block's discrete or abstract state

  static Dependencies All() { return {}; }
  /// No direct feedthrough: computed from state (and time, parameters) only. Typical for discrete controllers.
  static Dependencies StateOnly() { return {false, {}, true}; }
  /// Only these inputs (and time, parameters, continuous state), not the discrete state.
  static Dependencies Inputs(std::vector<int> ports) { return {false, std::move(ports), false}; }
  /// Every input, not the discrete state (a stateless function of its inputs: Gain, Adder, ...).
  static Dependencies AllInputs() { return {true, {}, false}; }
  /// Neither inputs nor discrete state (a Constant, or an output of continuous state only).
  static Dependencies None() { return {false, {}, false}; }

  bool DependsOnInput(int port) const;
};

/// A handle to an input port of a system, as used by DiagramBuilder::Connect.
struct InputPort {
  const System* system = nullptr;
  int index = -1;
  const PortDescription& description() const;
  /// "system_name.port_name"
  std::string FullName() const;
};

/// A handle to an output port of a system.
struct OutputPort {
  const System* system = nullptr;
  int index = -1;
  const PortDescription& description() const;
  std::string FullName() const;
};

// Typed handles, returned by LeafSystem's Declare*Port and by blocks' *_port() accessors. They are the plain
// handles above (DiagramBuilder::Connect takes them as they are) that also know what the port carries, so a block
// reads its input as EvalVectorInput(c, u_port_) or EvalInput(c, frame_port_) with the type deduced. The conversion
// to int (the port's index) keeps index-based code working.

/// A vector input port of `size()` doubles.
class VectorInputPort : public InputPort {
 public:
  VectorInputPort() = default;
  VectorInputPort(const System* system, int index, int size) : InputPort{system, index}, size_(size) {}
  int size() const { return size_; }
  operator int() const { return index; }  // NOLINT(google-explicit-constructor): the port's index

 private:
  int size_ = 0;
};

/// An abstract input port carrying one T.
template <typename T>
class AbstractInputPort : public InputPort {
 public:
  using ValueType = T;
  AbstractInputPort() = default;
  AbstractInputPort(const System* system, int index) : InputPort{system, index} {}
  operator int() const { return index; }  // NOLINT(google-explicit-constructor)
};

/// A vector output port of `size()` doubles.
class VectorOutputPort : public OutputPort {
 public:
  VectorOutputPort() = default;
  VectorOutputPort(const System* system, int index, int size) : OutputPort{system, index}, size_(size) {}
  int size() const { return size_; }
  operator int() const { return index; }  // NOLINT(google-explicit-constructor)

 private:
  int size_ = 0;
};

/// An abstract output port carrying one T.
template <typename T>
class AbstractOutputPort : public OutputPort {
 public:
  using ValueType = T;
  AbstractOutputPort() = default;
  AbstractOutputPort(const System* system, int index) : OutputPort{system, index} {}
  operator int() const { return index; }  // NOLINT(google-explicit-constructor)
};

}  // namespace palpate
