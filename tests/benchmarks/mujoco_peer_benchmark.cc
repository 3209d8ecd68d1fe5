// deps: palpate_diagrams mujoco
// The peer: MuJoCo (Debian libmujoco-dev) simulating palpate's WAM pressing a slab with one soft contact
// (tests/benchmarks/mujoco_peer.h: the model generated from palpate's WamConfig and checked against it, and the peer
// press), timed in the same run as palpate's own press of `palpate press` (the scenario's defaults) per material and
// plant (tests/benchmarks/press_timing.h, as in press_benchmark), and the ratio of their real-time factors on thread
// CPU time. A model that disagrees with palpate's stops the program (exit 1).
//
// Run: build/tests/benchmarks/mujoco_peer_benchmark [--materials polyurethane_30a,aluminum] [--plants fast,simbody]
#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "plant/wam_multibody.h"
#include "tests/benchmarks/mujoco_peer.h"
#include "tests/benchmarks/press_timing.h"

namespace palpate {
namespace {

int Main(int argc, char** argv) {
  std::vector<std::string> materials = {"polyurethane_30a"};
  std::vector<std::string> plants = {"fast", "simbody"};
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "mujoco_peer_benchmark: %s needs a value\n", flag.c_str());
      return 2;
    }
    const std::string value = argv[i + 1];
    try {
      if (flag == "--materials") {
        materials = bench::SplitList(value);
      } else if (flag == "--plants") {
        plants = bench::SplitList(value);
        for (const std::string& p : plants) ParseWamDynamics(p, "--plants");
      } else {
        std::fprintf(stderr, "mujoco_peer_benchmark: unknown option %s (--materials, --plants)\n", flag.c_str());
        return 2;
      }
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "mujoco_peer_benchmark: %s\n", e.what());
      return 2;
    }
  }
  const bench::PeerResult peer = bench::RunMujocoPeer();
  const bench::ModelCheck& check = peer.check;
  std::printf(
      "MuJoCo %s model generated from palpate's WamConfig (%d bodies, %d dofs); against palpate's model at 20 "
      "configurations, max relative difference: gravity torques %.1e, mass matrix (less armature) %.1e, "
      "facet position %.1e\n",
      peer.mujoco_version.c_str(), peer.bodies, peer.dofs, check.gravity, check.mass_matrix, check.facet_position);
  std::printf(
      "MuJoCo peer press: %.1f s simulated in %.3f s CPU, %.2f us per %g ms step, %.1fx real time; hold force "
      "%.3f N (target 10), %d warnings\n",
      peer.run.sim_s, peer.run.cpu_s, peer.us_per_step(), 1e3 * peer.timestep_s, peer.rt_cpu(), peer.run.hold_force_N,
      peer.run.warnings);
  std::fflush(stdout);

  std::printf("%-18s %-8s | %7s %7s %9s %8s %9s | %10s\n", "palpate press", "plant", "sim s", "cpu s", "us/rhs",
              "rt(cpu)", "F_hold N", "peer/this");
  for (const std::string& material : materials) {
    for (const std::string& plant : plants) {
      Scenario s;
      s.material = material;
      s.plant = plant;
      const bench::PressTiming run = bench::TimePress(s);
      const bench::PhaseCost& t = run.total;
      std::printf("%-18s %-8s | %7.2f %7.2f %9.2f %7.1fx %9.3f | %9.2fx\n", material.c_str(), plant.c_str(), t.sim_s,
                  t.cpu_s, t.us_per_rhs(), t.rt_cpu(), run.hold_force_true_N, peer.rt_cpu() / t.rt_cpu());
      std::fflush(stdout);
    }
  }
  std::printf("peer/this: MuJoCo's real-time factor over palpate's (thread CPU time, same run; > 1: MuJoCo faster)\n");
  return 0;
}

}  // namespace
}  // namespace palpate

int main(int argc, char** argv) {
  try {
    return palpate::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mujoco_peer_benchmark: %s\n", e.what());
    return 1;
  }
}
