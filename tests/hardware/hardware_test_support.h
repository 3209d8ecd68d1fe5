#pragma once
// Fixtures the hardware tests share: an emulated world without contact and a connected socket pair for the bridge.

#include <sys/socket.h>

#include <memory>
#include <stdexcept>

#include <Eigen/Geometry>

#include "hardware/emulated/emulated_wam_biotac.h"
#include "plant/compliant_object.h"
#include "plant/wam_biotac_plant.h"

namespace palpate::test {

/// The arm at its pressing pose, an aluminium plate 0.3 m below the facet: no contact. The lag behind real time is
/// measured but is not a fault (a host that stalls this VM made a 0.8 ms step come 10.8 ms late in CI); tests of
/// the lag limit set their own.
inline EmulatedWamBioTacConfig FreeSpaceWorld() {
  auto plant = std::make_shared<WamBioTacPlantConfig>();
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.5, 0.0, -0.5);
  plant->object = std::make_shared<AluminumPlate>(X_WO);
  EmulatedWamBioTacConfig c;
  c.plant = plant;
  c.max_lag_s = 0.0;
  return c;
}

/// Two connected SOCK_SEQPACKET ends, the bridge's transport: the client's (the device) and the server's (the
/// driver). The tests hand each end to the object that owns it.
struct SocketPair {
  int client = -1, server = -1;
  SocketPair() {
    int fds[2];
    if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) throw std::runtime_error("socketpair");
    client = fds[0];
    server = fds[1];
  }
};

}  // namespace palpate::test
