// Skeleton throughput (docs/PERFORMANCE.md, "Skeletons").
//
//   build/bin/toonamp-bench --benchmark_filter='Exaggerated|Skinning|MorphTargets|SpringChain'
//
// Counters are per element of work, per frame, on one core:
//  - ExaggeratedForward/J: sampling an exaggerated clip (rotation vectors about the median,
//    live C, 30 Hz keys) at 60 fps playback for J joints: local rotations + translations.
//    ns_per_joint. ozz-animation 0.16 built for AVX2 on this machine, alternated with ours,
//    took 10.7-11.9 ns/joint (measured in an earlier round; ozz is not in
//    Debian, so it is not rerun here; the 14-15 once quoted came from another machine).
//  - ExaggeratedRandomAccess/J: the same at random times over a 60 s clip (cold keys).
//  - Skinning/V: linear blend skinning of V vertices, 4 influences, position + normal,
//    ns_per_vertex (ozz 0.16, AVX2, on this machine alternated with ours: 4.75-5.13, as above).
//  - MorphTargets/V/T: apply_morph_targets on V vertices with T targets (positions and normals)
//    all at non-zero weights, what a character pays per frame and morphed mesh before skinning
//    (render::SkinnedCharacter::set_pose), ns_per_vertex.
//  - SpringChain/B: spring follow-through on 8-bone chains, B bones in all, 60 fps,
//    120 Hz internal step, ns_per_bone (Spine 4.2 physics: 107-156 ns per constraint).

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

#include "toonamp/skeleton/exaggerate.h"
#include "toonamp/skeleton/follow_through.h"
#include "toonamp/skeleton/skinning.h"

namespace {

using namespace toonamp;

// A chain-of-chains skeleton of `joints` joints and a clip of `seconds` at 30 Hz where every
// joint swings about all three axes with its own phase (seeded).
struct Rig {
  Skeleton skeleton;
  Clip clip;
};

Rig make_rig(int joints, double seconds) {
  Rig r;
  for (int j = 0; j < joints; ++j)
    r.skeleton.joints.push_back({"j" + std::to_string(j), j == 0 ? -1 : (j - 1) / 2,
                                 glm::vec3(0.f, 0.1f, 0.f), glm::quat(1, 0, 0, 0), false});
  r.clip.frame_time = 1.0 / 30.0;
  r.clip.frame_count = static_cast<int>(seconds * 30.0) + 1;
  r.clip.joint_count = joints;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.f, 6.28f);
  std::vector<glm::vec3> phase(joints);
  for (auto& p : phase) p = glm::vec3(u(rng), u(rng), u(rng));
  for (int f = 0; f < r.clip.frame_count; ++f)
    for (int j = 0; j < joints; ++j) {
      const float t = static_cast<float>(f / 30.0);
      const glm::vec3 a(0.6f * std::sin(2.1f * t + phase[j].x), 0.4f * std::sin(1.3f * t + phase[j].y),
                        0.5f * std::sin(3.2f * t + phase[j].z));
      r.clip.rotations.push_back(glm::quat(glm::vec3(a.x, a.y, a.z)));
      r.clip.translations.push_back(j == 0 ? glm::vec3(0.f, 1.f + 0.1f * std::sin(t), 0.f)
                                           : glm::vec3(0.f, 0.1f, 0.f));
    }
  return r;
}

void per(benchmark::State& state, const char* name, double items) {
  // Seconds per iteration / items, shown in nanoseconds.
  state.counters[name] =
      benchmark::Counter(static_cast<double>(state.iterations()) * items * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void ExaggeratedForward(benchmark::State& state) {
  const int joints = static_cast<int>(state.range(0));
  const Rig rig = make_rig(joints, 10.0);
  const ExaggeratedClip e = prepare_exaggeration(rig.skeleton, rig.clip, nullptr);
  Pose pose = rest_pose(rig.skeleton);
  double t = 0.0;
  float C = 10.f;
  for (auto _ : state) {
    sample(e, C, t, pose, Wrap::loop);
    benchmark::DoNotOptimize(pose.rotations.data());
    benchmark::ClobberMemory();
    t += 1.0 / 60.0;
    C = C > 20.f ? 10.f : C + 0.01f;  // C is live: it changes every frame
  }
  per(state, "ns_per_joint", joints);
}
BENCHMARK(ExaggeratedForward)->Arg(64)->Arg(256)->Arg(1024);

void ExaggeratedRandomAccess(benchmark::State& state) {
  const int joints = static_cast<int>(state.range(0));
  const Rig rig = make_rig(joints, 60.0);
  const ExaggeratedClip e = prepare_exaggeration(rig.skeleton, rig.clip, nullptr);
  Pose pose = rest_pose(rig.skeleton);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> when(0.0, e.duration());
  std::vector<double> times(4096);
  for (double& t : times) t = when(rng);
  size_t i = 0;
  for (auto _ : state) {
    sample(e, 12.f, times[i++ & 4095], pose);
    benchmark::DoNotOptimize(pose.rotations.data());
    benchmark::ClobberMemory();
  }
  per(state, "ns_per_joint", joints);
}
BENCHMARK(ExaggeratedRandomAccess)->Arg(64)->Arg(256)->Arg(1024);

void Skinning(benchmark::State& state) {
  const int vertices = static_cast<int>(state.range(0));
  SkinnedMesh mesh;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::uniform_int_distribution<int> joint(0, 63);
  for (int v = 0; v < vertices; ++v) {
    mesh.positions.emplace_back(u(rng), u(rng), u(rng));
    mesh.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 2)));
    mesh.joints.push_back({static_cast<std::uint16_t>(joint(rng)), static_cast<std::uint16_t>(joint(rng)),
                           static_cast<std::uint16_t>(joint(rng)), static_cast<std::uint16_t>(joint(rng))});
    glm::vec4 w(u(rng) + 1.1f, u(rng) + 1.1f, u(rng) + 1.1f, u(rng) + 1.1f);
    mesh.weights.push_back(w / (w.x + w.y + w.z + w.w));
  }
  std::vector<glm::mat4> matrices(64);
  for (int j = 0; j < 64; ++j)
    matrices[j] = glm::translate(glm::mat4_cast(glm::quat(glm::vec3(u(rng), u(rng), u(rng)))),
                                 glm::vec3(u(rng), u(rng), u(rng)));
  std::vector<glm::vec3> p(vertices), n(vertices);
  for (auto _ : state) {
    skin(mesh, matrices, p, n);
    benchmark::DoNotOptimize(p.data());
    benchmark::DoNotOptimize(n.data());
    benchmark::ClobberMemory();
  }
  per(state, "ns_per_vertex", vertices);
}
BENCHMARK(Skinning)->Arg(10000)->Arg(100000);

void MorphTargets(benchmark::State& state) {
  const int vertices = static_cast<int>(state.range(0)), targets = static_cast<int>(state.range(1));
  SkinnedMesh mesh;
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int v = 0; v < vertices; ++v) {
    mesh.positions.emplace_back(u(rng), u(rng), u(rng));
    mesh.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 2)));
  }
  mesh.targets.resize(static_cast<std::size_t>(targets));
  for (MorphTarget& t : mesh.targets)
    for (int v = 0; v < vertices; ++v) {
      t.positions.emplace_back(0.1f * u(rng), 0.1f * u(rng), 0.1f * u(rng));
      t.normals.emplace_back(0.1f * u(rng), 0.1f * u(rng), 0.1f * u(rng));
    }
  std::vector<float> weights(static_cast<std::size_t>(targets), 0.5f);
  std::vector<glm::vec3> p(vertices), n(vertices);
  int frame = 0;
  for (auto _ : state) {
    weights[0] = 0.25f + 0.001f * float(++frame % 500);  // changing, as a playing clip's
    apply_morph_targets(mesh, weights, p, n);
    benchmark::DoNotOptimize(p.data());
    benchmark::DoNotOptimize(n.data());
    benchmark::ClobberMemory();
  }
  per(state, "ns_per_vertex", vertices);
}
BENCHMARK(MorphTargets)->Args({10000, 1})->Args({10000, 3})->Args({100000, 3});

void SpringChain(benchmark::State& state) {
  const int bones = static_cast<int>(state.range(0));
  const int chains = bones / 8;
  Skeleton s;
  s.joints.push_back({"body", -1, glm::vec3(0.f), glm::quat(1, 0, 0, 0), false});
  std::vector<std::vector<int>> list;
  for (int c = 0; c < chains; ++c) {
    std::vector<int> chain;
    int parent = 0;
    for (int b = 0; b <= 8; ++b) {
      s.joints.push_back({"c", parent, b == 0 ? glm::vec3(0.05f * c, 0.f, 0.f) : glm::vec3(-0.1f, 0.f, 0.f),
                          glm::quat(1, 0, 0, 0), false});
      parent = s.size() - 1;
      chain.push_back(parent);
    }
    list.push_back(chain);
  }
  FollowThrough ft = make_follow_through(s, list);
  Pose pose = rest_pose(s);
  float t = 0.f;
  for (auto _ : state) {
    pose.translations[0] = glm::vec3(std::sin(3.f * t), 0.3f * std::sin(5.f * t), std::cos(2.f * t));
    pose.rotations[0] = glm::angleAxis(0.5f * std::sin(t), glm::vec3(0, 1, 0));
    for (int j = 1; j < s.size(); ++j) pose.rotations[j] = glm::quat(1, 0, 0, 0);
    apply_follow_through(s, ft, 1.f / 60.f, pose);
    benchmark::DoNotOptimize(pose.rotations.data());
    benchmark::ClobberMemory();
    t += 1.f / 60.f;
  }
  per(state, "ns_per_bone", bones);
}
BENCHMARK(SpringChain)->Arg(64)->Arg(512);

}  // namespace
