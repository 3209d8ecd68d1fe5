#pragma once
// ServeEmulator: the loop of `palpate emulator`: an EmulatedWamBioTac served over the bridge protocol as a stand-in
// for a real driver. Every arm period it sends the emulated arm state, sends each new BioTac frame, and applies the
// client's latest torque command; a stop record makes the emulated WAM hold its position; the session ends when
// the client stops or disconnects, or after max_s.

#include <string>

#include "hardware/bridge_server.h"
#include "hardware/emulated/emulated_wam_biotac.h"

namespace palpate {

struct EmulatorSessionResult {
  long arm_states_sent = 0, frames_sent = 0;
  long torque_commands = 0;
  std::string end;  ///< "stop: <reason>", "client closed", "client error: ...", "max time", "emulation fault: ..."
};

/// server must have accepted its client (BridgeServer::Accept or Handshake); device is configured and activated
/// here and deactivated at the end.
EmulatorSessionResult ServeEmulator(BridgeServer& server, EmulatedWamBioTac& device, double max_s);

}  // namespace palpate
