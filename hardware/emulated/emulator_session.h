#pragma once
// ServeEmulator: the loop of `palpate emulator`: an EmulatedWamBioTac served over the bridge protocol as a stand-in
// for a real driver. A stop record makes the emulated WAM hold its position; the session ends when the client stops
// or disconnects, or after max_s of wall time. Clients that connect meanwhile are told it is busy. A client's
// malformed record or non-finite torque command ends the session as failed, the arm holding and the client told.
//
// Real time (the device's config().lockstep false): it applies each torque command as it arrives (the world then
// steps: EmulatedWamBioTac's sync_to_commands) and sends each arm state, and each new BioTac frame (before it, as
// in lockstep), as soon as the world published it (EmulatedWamBioTac::WaitPublished), so the client's next tick
// reads the state its command produced whatever the phase between the two loops (a session clocked by its own 2 ms
// had up to a period of extra delay: a soft press bounced off).
// Lockstep (config().lockstep true; the server must have been built with BridgeServerOptions.lockstep, so the
// client knows): the order of bridge_protocol.h's Lockstep: the state of the first arm period, then for each torque
// command one world period under it, its new frame (if any) and its arm state. No wall-clock pacing: the world runs
// as fast as it and the client allow. A client silent for kLockstepCommandTimeoutS ends the session (the arm holds).
//
// Ground truth (truth_csv non-empty): one row per arm state sent: drv_t_s (the state's time stamp as sent, the key
// BridgeDevice's trace column drv_t_s matches) and the device's trace columns (EmulatedWamBioTac::trace_columns:
// the true contact force, the object's normal, the true facet). Written to truth_csv + ".part" and renamed to
// truth_csv when the session ends, so a reader never sees a half-written file as complete (a killed emulator leaves
// only the .part). In real time the truth is the latest the world published when the state was sent (its emu_t_s
// may differ from drv_t_s by a period); in lockstep it is exactly that state's.

#include <string>

#include "hardware/bridge_server.h"
#include "hardware/emulated/emulated_wam_biotac.h"

namespace palpate {

struct EmulatorSessionResult {
  long arm_states_sent = 0, frames_sent = 0;
  long torque_commands = 0;
  long truth_rows = 0;
  long refused_clients = 0;  ///< clients that connected during the session and were told "busy"
  std::string end;  ///< "stop: <reason>", "client closed", "client error: ...", "max time", "emulation fault: ...",
                    ///< "client silent" (lockstep), "stopped: <why>" (should_stop)
  /// The session ended on something wrong: a malformed or out-of-order record or a torque command that is not
  /// finite from the client (then told so with a fault record), or an emulation fault.
  bool failed = false;
};

/// Lockstep: the longest wall time the world waits for the client's next command.
constexpr double kLockstepCommandTimeoutS = 10.0;

/// server must have accepted its client (BridgeServer::Accept or Handshake); device is configured and activated
/// here and deactivated at the end. Throws std::runtime_error if truth_csv cannot be written.
/// should_stop (may be null): polled every period; when it returns a reason (non-null) the session ends there, the
/// arm holds, and the client gets a fault record with that reason (e.g. "SIGTERM received").
EmulatorSessionResult ServeEmulator(BridgeServer& server, EmulatedWamBioTac& device, double max_s,
                                    const std::string& truth_csv = "", const char* (*should_stop)() = nullptr);

}  // namespace palpate
