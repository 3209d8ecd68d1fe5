#include "systems/primitives/mux.h"

#include <numeric>
#include <string>

namespace palpate {

Mux::Mux(const std::vector<int>& input_sizes) {
  for (std::size_t i = 0; i < input_sizes.size(); ++i) DeclareVectorInputPort("u" + std::to_string(i), input_sizes[i]);
  const int total = std::accumulate(input_sizes.begin(), input_sizes.end(), 0);
  DeclareVectorOutputPort(
      "y", total,
      [this](const LeafContext& c, VectorRef y) {
        int offset = 0;
        for (int i = 0; i < num_input_ports(); ++i) {
          const auto u = EvalVectorInput(c, i);
          y.segment(offset, u.size()) = u;
          offset += static_cast<int>(u.size());
        }
      },
      Dependencies::AllInputs());
}

Demux::Demux(const std::vector<int>& output_sizes) {
  const int total = std::accumulate(output_sizes.begin(), output_sizes.end(), 0);
  const int u = DeclareVectorInputPort("u", total);
  int offset = 0;
  for (std::size_t i = 0; i < output_sizes.size(); ++i) {
    const int n = output_sizes[i];
    DeclareVectorOutputPort(
        "y" + std::to_string(i), n,
        [this, u, offset, n](const LeafContext& c, VectorRef y) { y = EvalVectorInput(c, u).segment(offset, n); },
        Dependencies::AllInputs());
    offset += n;
  }
}

}  // namespace palpate
