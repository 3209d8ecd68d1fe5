#include "hardware/tactile_device_source.h"

namespace palpate {

TactileDeviceSource::TactileDeviceSource() {
  DeclareAbstractState(BioTacFrame{});
  DeclareAbstractOutputPort<BioTacFrame>(
      "frame", BioTacFrame{}, [](const LeafContext& c, BioTacFrame* out) { *out = c.abstract_state<BioTacFrame>(0); },
      Dependencies::StateOnly());
}

void TactileDeviceSource::SetFrame(Context& context, const BioTacFrame& frame) const {
  context.get_mutable_abstract_state<BioTacFrame>(*this, 0) = frame;
}

}  // namespace palpate
