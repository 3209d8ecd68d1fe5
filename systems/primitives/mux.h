#pragma once
#include <vector>

#include "systems/framework/leaf_system.h"

namespace palpate {

/// Concatenates its inputs: y = [u0; u1; ...].
///
///   [ u0, u1, ... ] -> Mux -> [ y ]
class Mux final : public LeafSystem {
 public:
  explicit Mux(const std::vector<int>& input_sizes);
  const VectorInputPort& u_port(int i) const { return u_.at(static_cast<std::size_t>(i)); }
  const VectorOutputPort& y_port() const { return y_; }

 private:
  std::vector<VectorInputPort> u_;
  VectorOutputPort y_;
};

/// Splits its input: [y0; y1; ...] = u.
///
///   [ u ] -> Demux -> [ y0, y1, ... ]
class Demux final : public LeafSystem {
 public:
  explicit Demux(const std::vector<int>& output_sizes);
  const VectorInputPort& u_port() const { return u_; }
  const VectorOutputPort& y_port(int i) const { return y_.at(static_cast<std::size_t>(i)); }

 private:
  VectorInputPort u_;
  std::vector<VectorOutputPort> y_;
};

}  // namespace palpate
