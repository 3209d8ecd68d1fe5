#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// A constant vector source.
///
///   Constant:  (no inputs) -> [ y ]
/// The value is a numeric parameter ("value"), so a context can change it without rebuilding the diagram.
class Constant final : public LeafSystem {
 public:
  explicit Constant(const Eigen::VectorXd& value);
  const VectorOutputPort& y_port() const { return y_; }

 private:
  VectorOutputPort y_;
};

/// A constant of any C++ type, on an abstract output port "y".
template <typename T>
class AbstractConstant final : public LeafSystem {
 public:
  explicit AbstractConstant(T value) : value_(std::move(value)) {
    y_ = DeclareAbstractOutputPort<T>(
        "y", value_, [this](const LeafContext&, T* out) { *out = value_; }, Dependencies::None());
  }
  const AbstractOutputPort<T>& y_port() const { return y_; }

 private:
  T value_;
  AbstractOutputPort<T> y_;
};

}  // namespace palpate
