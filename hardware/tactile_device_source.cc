#include "hardware/tactile_device_source.h"

namespace palpate {

TactileDeviceSource::TactileDeviceSource() {
  frame_ = DeclareAbstractState(BioTacFrame{});
  DeclareAbstractOutputPort<BioTacFrame>(
      "frame", BioTacFrame{}, [this](const LeafContext& c, BioTacFrame* out) { *out = c.abstract_state(frame_); },
      Dependencies::StateOnly());
}

void TactileDeviceSource::SetFrame(Context& context, const BioTacFrame& frame) const {
  context.get_mutable_abstract_state<BioTacFrame>(*this, frame_.index()) = frame;
}

}  // namespace palpate
