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
};

/// Splits its input: [y0; y1; ...] = u.
///
///   [ u ] -> Demux -> [ y0, y1, ... ]
class Demux final : public LeafSystem {
 public:
  explicit Demux(const std::vector<int>& output_sizes);
};

}  // namespace palpate
