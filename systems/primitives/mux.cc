#include "systems/primitives/mux.h"

#include <numeric>
#include <string>

namespace palpate {

Mux::Mux(const std::vector<int>& input_sizes) {
  for (std::size_t i = 0; i < input_sizes.size(); ++i)
    u_.push_back(DeclareVectorInputPort("u" + std::to_string(i), input_sizes[i]));
  const int total = std::accumulate(input_sizes.begin(), input_sizes.end(), 0);
  y_ = DeclareVectorOutputPort(
      "y", total,
      [this](const LeafContext& c, VectorRef y) {
        int offset = 0;
        for (const VectorInputPort& u : u_) {
          y.segment(offset, u.size()) = EvalVectorInput(c, u);
          offset += u.size();
        }
      },
      Dependencies::AllInputs());
}

Demux::Demux(const std::vector<int>& output_sizes) {
  const int total = std::accumulate(output_sizes.begin(), output_sizes.end(), 0);
  u_ = DeclareVectorInputPort("u", total);
  int offset = 0;
  for (std::size_t i = 0; i < output_sizes.size(); ++i) {
    const int n = output_sizes[i];
    y_.push_back(DeclareVectorOutputPort(
        "y" + std::to_string(i), n,
        [this, offset, n](const LeafContext& c, VectorRef y) { y = EvalVectorInput(c, u_).segment(offset, n); },
        Dependencies::AllInputs()));
    offset += n;
  }
}

}  // namespace palpate
