// deps: palpate_plant
// Time per SkinContact::Evaluate (ns) with the fingertip pressed into neoprene 50A at about 5 N, facet normal to
// the surface, for 100 to 2000 patches. The pose moves by +-1 um between calls, as between integrator stages, so
// the warm start is close but not exact.
#include <benchmark/benchmark.h>

#include <cmath>

#include "plant/biotac_core_geometry.h"
#include "plant/skin_contact.h"

namespace palpate {
namespace {

Eigen::Isometry3d PressPose(double depth) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(3.14159265358979 / 6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d c_O = X.linear() * Eigen::Vector3d(3.031e-3, 0, -3.330e-3);
  X.translation() = Eigen::Vector3d(0, 0, 1.6e-3 - c_O.z() - depth);
  return X;
}

void Evaluate(benchmark::State& state, const char* material, double force) {
  SkinMeshOptions mo;
  mo.num_patches = static_cast<int>(state.range(0));
  const SkinContact contact(BioTacCoreGeometry().MakeSkinMesh(mo));
  const CompliantSlab slab(MaterialByName(material));
  SkinState skin;
  skin.Resize(contact.shared_mesh());
  SkinContactWorkspace ws = contact.MakeWorkspace();
  SkinContactResult r;
  double depth = 0.0;
  do {
    depth += 0.01e-3;
    contact.Evaluate(PressPose(depth), Vector6d::Zero(), slab, Eigen::Vector3d::Zero(), &ws, &skin, &r);
  } while (r.normal_force < force);
  Vector6d V = Vector6d::Zero();
  V(5) = -1e-3;
  const Eigen::Vector3d shear(1e-4, 0, 0);
  long it = 0, inner = 0, outer = 0;
  for (auto _ : state) {
    contact.Evaluate(PressPose(depth + ((it & 1) ? 1e-6 : -1e-6)), V, slab, shear, &ws, &skin, &r);
    benchmark::DoNotOptimize(r.F_B_W);
    inner += r.inner_iterations;
    outer += r.outer_iterations;
    ++it;
  }
  state.counters["patches"] = contact.mesh().num_patches();
  state.counters["in_contact"] = r.num_contact_patches;
  state.counters["newton_P"] = static_cast<double>(outer) / it;
  state.counters["patch_iters"] = static_cast<double>(inner) / it;
  state.counters["F_N"] = r.normal_force;
  // CPU time per evaluation over the mesh's patch count (the speed target is per patch of the whole mesh).
  state.counters["ns_per_patch"] = benchmark::Counter(
      1e-9 * contact.mesh().num_patches(), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_SkinContactEvaluate(benchmark::State& state) { Evaluate(state, "neoprene_50a", 5.0); }
// The hardest case of the paper's experiment: the softest sample at the 10 N hold, the finger sunk ~15 mm.
void BM_SkinContactEvaluate30ooAt10N(benchmark::State& state) { Evaluate(state, "polyurethane_30oo", 10.0); }
void BM_SkinContactEvaluateAluminumAt10N(benchmark::State& state) { Evaluate(state, "aluminum", 10.0); }
BENCHMARK(BM_SkinContactEvaluate)->Arg(100)->Arg(200)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_SkinContactEvaluate30ooAt10N)->Arg(200)->Arg(800)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_SkinContactEvaluateAluminumAt10N)->Arg(800)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace palpate

BENCHMARK_MAIN();
