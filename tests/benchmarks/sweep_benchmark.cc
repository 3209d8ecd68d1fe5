// deps: palpate_diagrams Threads::Threads
// Parallel speedup of `palpate sweep` (the target: a 40-press sweep with --jobs 2 at least 1.7x faster than with
// --jobs 1). The same sweep runs into a fresh directory once with one worker thread and once with two; the table
// gives both wall times, presses per minute and the speedup.
//
//   sweep_benchmark [--presses N] [--press short|paper] [--out DIR] [benchmark flags]
//
// --presses N (a multiple of 5, default 40): the five materials, each from N/5 poses (tilt pairs, no offset), every
//   press with its own input-derived seed (so every press also calibrates its sensor on the force plate, as a
//   sweep does).
// --press paper (default): the paper's press (10 N, 800 patches, 2 s hold; about 15-20 s wall each in 2026-12).
// --press short: 2 N, 200 patches, 0.3 s hold, surface 2 mm below the skin (tests/diagrams/press_test.cc's press),
//   for a quick measurement (the same code path with less simulated time).
// The speedup is only meaningful on an otherwise idle machine with >= 2 cores; the table shows the CPU time each
// sweep used and cpu/wall, the cores it got, and warns when the machine was too busy to measure.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "diagrams/sweep.h"

namespace palpate {
namespace {

struct Config {
  int presses = 40;
  std::string press = "paper";
  std::string out = "/tmp/palpate_sweep_benchmark";
};

SweepSpec MakeSpec(const Config& c) {
  SweepSpec spec;
  spec.materials = {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo", "polyurethane_30oo"};
  for (int i = 0; i < c.presses / 5; ++i)
    spec.tilts_deg.push_back({static_cast<double>((i * 7) % 17 - 8), static_cast<double>((i * 5) % 13 - 6)});
  if (c.press == "short") {
    spec.base.patches = 200;
    spec.base.target_force_N = 2.0;
    spec.base.hold_s = 0.3;
    spec.base.surface_gap_mm = 2.0;
  }
  return spec;
}

double g_wall[3] = {0, 0, 0}, g_cpu[3] = {0, 0, 0}, g_load[3] = {0, 0, 0};
int g_failed[3] = {0, 0, 0};

void BM_Sweep(benchmark::State& state, Config c) {
  const int jobs = static_cast<int>(state.range(0));
  const SweepSpec spec = MakeSpec(c);
  for (auto _ : state) {
    const std::string dir = fmt::format("{}/jobs{}", c.out, jobs);
    std::filesystem::remove_all(dir);
    // In a child process: the force-plate calibrations are cached per process, and the second sweep must not
    // find the first one's (both start cold, as `palpate sweep` does).
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    const pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      SweepReport child;
      try {
        SweepOptions o;
        o.jobs = jobs;
        child = RunSweep(spec, dir, o);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "sweep_benchmark: %s\n", e.what());
        child.failed = -1;
      }
      const ssize_t written = write(fds[1], &child, sizeof(child));
      _exit(written == static_cast<ssize_t>(sizeof(child)) ? 0 : 1);
    }
    close(fds[1]);
    SweepReport r;
    const ssize_t got = read(fds[0], &r, sizeof(r));
    close(fds[0]);
    int status = 0;
    struct rusage usage {};
    wait4(pid, &status, 0, &usage);
    g_cpu[jobs] =
        usage.ru_utime.tv_sec + 1e-6 * usage.ru_utime.tv_usec + usage.ru_stime.tv_sec + 1e-6 * usage.ru_stime.tv_usec;
    double load[1] = {0};
    getloadavg(load, 1);
    g_load[jobs] = load[0];
    if (got != static_cast<ssize_t>(sizeof(r)) || r.failed < 0) {
      state.SkipWithError("the sweep failed (see stderr)");
      break;
    }
    g_wall[jobs] = r.wall_s;
    g_failed[jobs] = r.failed;
    state.SetIterationTime(r.wall_s);
    state.counters["presses"] = r.ran;
    state.counters["failed"] = r.failed;
    state.counters["s_per_press"] = r.wall_s / std::max(1, r.ran);
  }
}

}  // namespace
}  // namespace palpate

int main(int argc, char** argv) {
  palpate::Config c;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--presses" && i + 1 < argc)
      c.presses = std::atoi(argv[++i]);
    else if (a == "--press" && i + 1 < argc)
      c.press = argv[++i];
    else if (a == "--out" && i + 1 < argc)
      c.out = argv[++i];
    else
      rest.push_back(argv[i]);
  }
  if (c.presses < 5 || c.presses % 5 != 0 || (c.press != "short" && c.press != "paper")) {
    std::fprintf(stderr,
                 "sweep_benchmark: --presses must be a positive multiple of 5 (got %d) and --press short or "
                 "paper (got '%s')\n",
                 c.presses, c.press.c_str());
    return 2;
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  for (int jobs : {1, 2})
    benchmark::RegisterBenchmark(fmt::format("sweep/{}_presses/{}", c.presses, c.press).c_str(), palpate::BM_Sweep, c)
        ->Arg(jobs)
        ->Iterations(1)
        ->UseManualTime()
        ->Unit(benchmark::kSecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (palpate::g_wall[1] > 0 && palpate::g_wall[2] > 0) {
    const double speedup = palpate::g_wall[1] / palpate::g_wall[2];
    fmt::print("\n{} presses ({} press), {} hardware threads\n", c.presses, c.press,
               std::thread::hardware_concurrency());
    fmt::print("{:>6} {:>10} {:>10} {:>12} {:>14} {:>8} {:>10}\n", "jobs", "wall_s", "cpu_s", "cpu/wall", "presses/min",
               "failed", "load_after");
    for (int j : {1, 2})
      fmt::print("{:>6} {:>10.1f} {:>10.1f} {:>12.2f} {:>14.2f} {:>8} {:>10.2f}\n", j, palpate::g_wall[j],
                 palpate::g_cpu[j], palpate::g_cpu[j] / palpate::g_wall[j], 60.0 * c.presses / palpate::g_wall[j],
                 palpate::g_failed[j], palpate::g_load[j]);
    fmt::print("speedup jobs 2 / jobs 1 (wall): {:.2f}x (target >= 1.7x): {}\n", speedup,
               speedup >= 1.7 ? "met" : "NOT met");
    // On a shared machine the wall times depend on the other load; the CPU time does not. cpu/wall is the number
    // of cores the sweep got: the speedup only measures the sweep if jobs 2 got about 2 cores and jobs 1 about 1.
    fmt::print("cpu time jobs 2 / jobs 1: {:.2f} (about 1: the parallel presses do not slow each other)\n",
               palpate::g_cpu[2] / palpate::g_cpu[1]);
    if (palpate::g_cpu[2] / palpate::g_wall[2] < 1.8 || palpate::g_cpu[1] / palpate::g_wall[1] < 0.9)
      fmt::print(
          "warning: the machine was busy (cores obtained: {:.2f} at jobs 1, {:.2f} at jobs 2): the wall "
          "speedup above says nothing about the sweep; run again on an idle machine\n",
          palpate::g_cpu[1] / palpate::g_wall[1], palpate::g_cpu[2] / palpate::g_wall[2]);
  }
  return 0;
}
