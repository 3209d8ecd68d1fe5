#pragma once
// Named state: what a block's Declare*State returns instead of an offset it would keep by hand.
//
//   tau_ = DeclareDiscreteState<7>("tau", Vector7d::Zero());      // a named slice of the discrete state vector
//   index_ = DeclareDiscreteState("ring_index", 0.0);             // one double
//   ... y = tau_(c.discrete_state());   tau_(next.discrete()) = ...;   ++index_(next.discrete());
//
//   state_ = DeclareAbstractState(SupervisorState{});             // state backed by a struct
//   ... const SupervisorState& s = c.abstract_state(state_);   next.abstract(state_).phase = ...;
//
// A slot applied to a vector gives its slice: the double itself for one element, a fixed-size segment for N > 1, a
// dynamic segment for Eigen::Dynamic. Slots of one block never overlap (each declaration appends).

#include <Eigen/Core>

namespace palpate {

template <int N = Eigen::Dynamic>
class DiscreteStateSlot {
 public:
  DiscreteStateSlot() = default;
  DiscreteStateSlot(int offset, int size) : offset_(offset), size_(size) {}
  int offset() const { return offset_; }
  int size() const { return size_; }

  /// The slot's slice of x (the block's discrete state, current or next).
  template <typename Vector>
  decltype(auto) operator()(Vector&& x) const {
    if constexpr (N == 1) {
      return x[offset_];
    } else if constexpr (N == Eigen::Dynamic) {
      return x.segment(offset_, size_);
    } else {
      return x.template segment<N>(offset_);
    }
  }

 private:
  int offset_ = -1;
  int size_ = 0;
};

/// One abstract state value of type T (a struct that holds a block's whole state, say).
template <typename T>
class AbstractStateSlot {
 public:
  using ValueType = T;
  AbstractStateSlot() = default;
  explicit AbstractStateSlot(int index) : index_(index) {}
  int index() const { return index_; }
  operator int() const { return index_; }  // NOLINT(google-explicit-constructor): index-based code

 private:
  int index_ = -1;
};

}  // namespace palpate
