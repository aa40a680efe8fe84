// Runtime benchmarks (docs/PERFORMANCE.md "Runtime"): the lattice step with every amplifier on,
// stroke embedding and deformation, a 100-object frame.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "toonamp/toonamp.h"

namespace {

using namespace toonamp;

// A filled square of side `size` at `c`: outline plus hatching (solid cells, trail sources).
std::vector<Stroke> square(glm::vec2 c, float size) {
  std::vector<Stroke> s;
  const float h = 0.5f * size;
  for (int k = 0; k <= 6; ++k) {
    Stroke line;
    for (int i = 0; i <= 16; ++i)
      line.points.push_back({c + glm::vec2(-h + size * float(i) / 16.f, -h + size * float(k) / 6.f), 3.f});
    s.push_back(line);
  }
  return s;
}

AmplifierSettings everything() {
  AmplifierSettings a;
  a.slow_in_out.enabled = true;
  a.squash_stretch.enabled = true;
  a.follow_through.enabled = true;
  a.arcs.enabled = true;
  a.secondary_motion.enabled = true;
  a.anticipation.enabled = true;
  a.staging.enabled = true;
  a.staging.threshold = 0.f;  // trails always on
  a.time_warp.enabled = true;
  return a;
}

ObjectDesc object(glm::vec2 c, float size, int cells, int variant) {
  ObjectDesc d;
  d.strokes = square(c, size);
  d.lattice.resolution = cells;
  d.lattice.margin = 0.f;
  d.motion.kind = MotionKind::kTranslation;
  for (int i = 0; i <= 32; ++i) {
    const float t = float(i) / 32.f;
    d.motion.translation.push_back({2.f * t, c + glm::vec2(300.f * t, 60.f * std::sin(6.28318f * t + float(variant)))});
  }
  d.amplifiers = everything();
  return d;
}

// Steps `world` one internal step per iteration (the outputs are not read, so not written: the
// lattice step alone); reports ns per node per internal step.
void run_steps(benchmark::State& state, World& world, std::size_t nodes) {
  const float h = world.settings().fixed_dt;
  for (int k = 0; k < 30; ++k) world.step(h);  // warm up: trails full, follow-through moving
  const auto before = world.stats().internal_steps;
  for (auto _ : state) {
    world.step(h);
    benchmark::ClobberMemory();
  }
  const double iters = double(world.stats().internal_steps - before);
  state.counters["nodes"] = double(nodes);
  state.counters["ns_per_node_iter"] =
      benchmark::Counter(iters * double(nodes) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_LatticeStep_32x32(benchmark::State& state) {
  World world;
  ObjectId id;
  if (!world.create_object(object({0.f, 0.f}, 320.f, 32, 0), id).ok()) state.SkipWithError("create");
  run_steps(state, world, world.lattice(id).x.size());
}
BENCHMARK(BM_LatticeStep_32x32);

void BM_LatticeStep_1000x8x8(benchmark::State& state) {
  World world;
  std::size_t nodes = 0;
  for (int k = 0; k < 1000; ++k) {
    ObjectId id;
    if (!world.create_object(object({float(k % 40) * 90.f, float(k / 40) * 90.f}, 80.f, 8, k), id).ok())
      state.SkipWithError("create");
    nodes += world.lattice(id).x.size();
  }
  run_steps(state, world, nodes);
}
BENCHMARK(BM_LatticeStep_1000x8x8);

void BM_Frame_100x16x16(benchmark::State& state) {
  World world;
  std::vector<ObjectId> ids;
  for (int k = 0; k < 100; ++k) {
    ObjectId id;
    if (!world.create_object(object({float(k % 10) * 170.f, float(k / 10) * 170.f}, 160.f, 16, k), id).ok())
      state.SkipWithError("create");
    ids.push_back(id);
  }
  for (int k = 10; k < 100; k += 10) (void)world.set_parent(ids[std::size_t(k)], ids[std::size_t(k - 10)]);
  for (int k = 0; k < 30; ++k) world.step(1.f / 60.f);
  float sink = 0.f;
  for (auto _ : state) {
    world.step(1.f / 60.f);  // a 60 Hz frame: two internal steps
    for (ObjectId id : ids) {  // and what a renderer reads: strokes, trails, lattice
      for (std::size_t k = 0; k < world.stroke_count(id); ++k) sink += world.deformed_stroke(id, k)[0].x;
      for (const Trail& t : world.trails(id)) sink += t.points[0].x;
      sink += world.lattice(id).x[0];
    }
    benchmark::DoNotOptimize(sink);
  }
  state.counters["ms_per_frame"] =
      benchmark::Counter(double(state.iterations()) * 1e-3, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Frame_100x16x16)->Unit(benchmark::kMicrosecond);

// The solver's kernel alone (shape-matching goals, no integration, no amplifier) at 32×32 cells.
void BM_ShapeMatchGoals_32x32(benchmark::State& state) {
  const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {320.f, 320.f}, {.resolution = 32, .margin = 0.f});
  const std::size_t n = std::size_t(g.node_count());
  std::vector<float> x(n), y(n), qx(n), qy(n), gx(n), gy(n);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = std::size_t(g.index(i, j));
      qx[k] = g.rest(i, j).x, qy[k] = g.rest(i, j).y;
      x[k] = qx[k] + std::sin(0.3f * float(j)), y[k] = qy[k] + std::cos(0.2f * float(i));
    }
  ShapeMatcher m;
  m.resize(g.nx, g.ny);
  for (auto _ : state) {
    m.goals(1, x, y, qx, qy, gx, gy);
    benchmark::DoNotOptimize(gx.data());
  }
  state.counters["ns_per_node_iter"] = benchmark::Counter(double(state.iterations()) * double(n) * 1e-9,
                                                          benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ShapeMatchGoals_32x32);

// Follow-through only (the dynamics stage with its solver) at 32×32 cells: what the amplifiers add
// on top is the difference to BM_LatticeStep_32x32.
void BM_FollowThroughOnly_32x32(benchmark::State& state) {
  World world;
  ObjectDesc d = object({0.f, 0.f}, 320.f, 32, 0);
  d.amplifiers = {};
  d.amplifiers.follow_through.enabled = true;
  ObjectId id;
  if (!world.create_object(d, id).ok()) state.SkipWithError("create");
  run_steps(state, world, world.lattice(id).x.size());
}
BENCHMARK(BM_FollowThroughOnly_32x32);

// Follow-through only over 1000 objects of 8×8 cells: the dynamics stage at 9×9 nodes, where
// per-pass set-up and remainders weigh most.
void BM_FollowThroughOnly_1000x8x8(benchmark::State& state) {
  World world;
  std::size_t nodes = 0;
  for (int k = 0; k < 1000; ++k) {
    ObjectDesc d = object({float(k % 40) * 90.f, float(k / 40) * 90.f}, 80.f, 8, k);
    d.amplifiers = {};
    d.amplifiers.follow_through.enabled = true;
    ObjectId id;
    if (!world.create_object(d, id).ok()) state.SkipWithError("create");
    nodes += world.lattice(id).x.size();
  }
  run_steps(state, world, nodes);
}
BENCHMARK(BM_FollowThroughOnly_1000x8x8);

// What each amplifier costs: the lattice step with every amplifier on but one (the label says
// which; "none" = all on), for one 32×32 object and for 1000 objects of 8×8 (args: cells, which).
// The difference to the all-on step is what that amplifier adds; leaving out arcs, slow-in/out or
// squash & stretch also leaves out the time warp, which needs all three.
void BM_LatticeStep_AllBut(benchmark::State& state) {
  static constexpr const char* kNames[] = {"none",         "slow_in_out",  "squash_stretch", "follow_through",
                                           "arcs",         "secondary",    "anticipation",   "staging",
                                           "time_warp"};
  const int cells = int(state.range(0)), which = int(state.range(1));
  const int count = cells == 32 ? 1 : 1000;
  const float size = cells == 32 ? 320.f : 80.f;
  World world;
  std::size_t nodes = 0;
  for (int k = 0; k < count; ++k) {
    ObjectDesc d = object({float(k % 40) * (size + 10.f), float(k / 40) * (size + 10.f)}, size, cells, k);
    AmplifierSettings& a = d.amplifiers;
    bool* off[] = {nullptr,
                   &a.slow_in_out.enabled,
                   &a.squash_stretch.enabled,
                   &a.follow_through.enabled,
                   &a.arcs.enabled,
                   &a.secondary_motion.enabled,
                   &a.anticipation.enabled,
                   &a.staging.enabled,
                   &a.time_warp.enabled};
    if (off[which]) *off[which] = false;
    ObjectId id;
    if (!world.create_object(d, id).ok()) state.SkipWithError("create");
    nodes += world.lattice(id).x.size();
  }
  state.SetLabel(kNames[which]);
  run_steps(state, world, nodes);
}
BENCHMARK(BM_LatticeStep_AllBut)->ArgsProduct({{32, 8}, benchmark::CreateDenseRange(0, 8, 1)});

std::vector<glm::vec2> random_points(const LatticeGrid& g, std::size_t n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> ux(g.origin.x, g.origin.x + g.cell_size * float(g.nx - 1));
  std::uniform_real_distribution<float> uy(g.origin.y, g.origin.y + g.cell_size * float(g.ny - 1));
  std::vector<glm::vec2> p(n);
  for (auto& q : p) q = {ux(rng), uy(rng)};
  return p;
}

void BM_EmbedStrokePoints(benchmark::State& state) {
  const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {320.f, 320.f}, {.resolution = 32});
  const std::vector<glm::vec2> pts = random_points(g, 100000);
  Embedding e;
  embed_points(g, pts, e);
  for (auto _ : state) {
    embed_points(g, pts, e);
    benchmark::DoNotOptimize(e.fx.data());
  }
  state.counters["ns_per_point"] = benchmark::Counter(double(state.iterations()) * double(pts.size()) * 1e-9,
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EmbedStrokePoints);

void BM_DeformStrokePoints(benchmark::State& state) {
  const LatticeGrid g = make_lattice_grid({0.f, 0.f}, {320.f, 320.f}, {.resolution = 32});
  const std::vector<glm::vec2> pts = random_points(g, 100000);
  Embedding e;
  embed_points(g, pts, e);
  std::vector<float> x, y, coeffs(std::size_t(g.cell_count()) * 8);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) x.push_back(g.rest(i, j).x + std::sin(float(j))), y.push_back(g.rest(i, j).y);
  std::vector<glm::vec2> out(pts.size());
  for (auto _ : state) {
    bilinear_coefficients(g, x, y, coeffs);
    deform_points(e, coeffs, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["ns_per_point"] = benchmark::Counter(double(state.iterations()) * double(pts.size()) * 1e-9,
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DeformStrokePoints);

}  // namespace
