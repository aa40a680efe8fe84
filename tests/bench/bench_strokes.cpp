// Stroke rendering throughput (docs/PERFORMANCE.md, "Stroke rendering").
//
//   build/bin/toonamp-bench --benchmark_filter=Stroke
//
// The scene: 1000 strokes x 64 points at 1280x720 (seeded random pen paths, widths 2-14 px,
// a third of them translucent), on the device Device::create picks (lavapipe without a GPU).
// Times are wall-clock (UseRealTime): the GPU, or lavapipe's threads, do the work.
//  - StrokeFrame: tessellate + upload + draw + wait, no readback. Counters: frames/s,
//    triangles/s, and ratio_to_raw = (time of a RawTriangleFrame) / (time of a StrokeFrame),
//    both measured in this benchmark, alternating.
//  - RawTriangleFrame: the ceiling -- the very same triangles, uploaded once, through a
//    pass-through vertex shader and a constant colour, no blending or depth test.
//  - EmptyFrame: clear + submit + wait. OneStrokeFrame: the smallest real frame; its counter
//    overhead_vs_empty = (one-stroke frame time) / (empty frame time), measured alternating.
//  - Tessellate: the CPU half alone.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>

#include "toonamp/render/device.h"
#include "toonamp/render/stroke_renderer.h"

namespace {

using namespace toonamp;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kWidth = 1280, kHeight = 720;

render::Device& device() {
  static std::unique_ptr<render::Device> d = render::Device::create();
  return *d;
}

render::StrokeRenderer& renderer() {
  static render::StrokeRenderer r(device());
  return r;
}

render::Frame frame() {
  render::Frame f;
  f.width = kWidth;
  f.height = kHeight;
  return f;
}

// Pen paths: a smoothly turning direction (curvature radius 65 px and up, so a stroke may
// cross another but seldom itself), 6-10 px steps, pressure rising and falling.
const std::vector<Stroke>& scene() {
  static const std::vector<Stroke> strokes = [] {
    std::mt19937 rng(2024);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    std::vector<Stroke> out(1000);
    for (auto& s : out) {
      glm::vec2 p{u(rng) * kWidth, u(rng) * kHeight};
      float heading = u(rng) * 6.2831853f, turn = (u(rng) - 0.5f) * 0.3f;
      const float base = 2.f + 8.f * u(rng);
      for (int i = 0; i < 64; ++i) {
        const float t = float(i) / 63.f;
        s.points.push_back({p, base * (0.6f + 0.8f * std::sin(3.14159f * t)) * 0.5f + base * 0.5f});
        turn = std::clamp(turn + (u(rng) - 0.5f) * 0.1f, -0.12f, 0.12f);  // radius >= ~65 px
        heading += turn;
        p += glm::vec2(std::cos(heading), std::sin(heading)) * (6.f + 4.f * u(rng));
      }
      s.color = {u(rng), u(rng), u(rng), u(rng) < 0.33f ? 0.5f : 1.f};
    }
    return out;
  }();
  return strokes;
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

void add_device_context() {
  static bool done = false;
  if (!done) benchmark::AddCustomContext("toonamp_device", device().name());
  done = true;
}

void StrokeFrame(benchmark::State& state) {
  add_device_context();
  auto& r = renderer();
  const auto f = frame();
  r.set_raw_triangles(f, scene());
  double ours = 0, raw = 0;
  std::int64_t frames = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    r.draw(f, scene());
    const auto t1 = Clock::now();
    state.PauseTiming();
    r.draw_raw_triangles();  // alternating, so both see the same machine load
    const auto t2 = Clock::now();
    state.ResumeTiming();
    ours += seconds(t1 - t0);
    raw += seconds(t2 - t1);
    ++frames;
  }
  r.draw(f, scene());
  const double triangles = r.last_stats().triangles;
  state.counters["frames_per_s"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
  state.counters["triangles_per_s"] = benchmark::Counter(triangles * double(frames), benchmark::Counter::kIsRate);
  state.counters["triangles"] = triangles;
  state.counters["draw_calls"] = r.last_stats().draw_calls;
  state.counters["ratio_to_raw"] = (raw / double(frames)) / (ours / double(frames));
  state.counters["raw_frames_per_s"] = double(frames) / raw;
}
BENCHMARK(StrokeFrame)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);

void RawTriangleFrame(benchmark::State& state) {
  add_device_context();
  auto& r = renderer();
  r.set_raw_triangles(frame(), scene());
  for (auto _ : state) r.draw_raw_triangles();
  const double triangles = r.last_stats().triangles;
  state.counters["frames_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["triangles_per_s"] =
      benchmark::Counter(triangles * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(RawTriangleFrame)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

void EmptyFrame(benchmark::State& state) {
  add_device_context();
  auto& r = renderer();
  const auto f = frame();
  for (auto _ : state) r.draw(f, {});
  state.counters["frames_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(EmptyFrame)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

void OneStrokeFrame(benchmark::State& state) {
  add_device_context();
  auto& r = renderer();
  const auto f = frame();
  Stroke s;
  s.points = {{{100.f, 100.f}, 4.f}, {{140.f, 120.f}, 4.f}};
  double one = 0, empty = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    r.draw(f, std::span(&s, 1));
    const auto t1 = Clock::now();
    state.PauseTiming();
    r.draw(f, {});
    const auto t2 = Clock::now();
    state.ResumeTiming();
    one += seconds(t1 - t0);
    empty += seconds(t2 - t1);
  }
  state.counters["frames_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["overhead_vs_empty"] = one / empty;
}
BENCHMARK(OneStrokeFrame)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

void Tessellate(benchmark::State& state) {
  render::StrokeGeometry g;
  for (auto _ : state) {
    render::tessellate_strokes(scene(), {}, g);
    benchmark::DoNotOptimize(g.segments.data());
  }
  state.counters["segments_per_s"] =
      benchmark::Counter(double(g.segments.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["competitors"] = double(g.competitors.size());
  double window = 0, compares = 0, cut = 0;
  for (const auto& seg : g.segments) {
    window += seg.before + seg.after;
    compares += (seg.joins & render::StrokeSegment::kComparesNeighbours) ? 1 : 0;
    cut += ((seg.joins & render::StrokeSegment::kJoinedToPrevious) ? 1 : 0) + ((seg.joins & render::StrokeSegment::kJoinedToNext) ? 1 : 0);
  }
  state.counters["comparing_fraction"] = compares / double(g.segments.size());
  state.counters["cut_ends_fraction"] = cut / double(2 * g.segments.size());
  state.counters["mean_window"] = window / double(g.segments.size());
  render::DrawPlan plan;
  render::plan_draws(g, kWidth, kHeight, plan);
  double compared = 0;
  for (const auto& d : plan.draws) compared += d.compares ? d.count : 0;
  state.counters["draws"] = double(plan.draws.size());
  state.counters["compared_fraction"] = compared / double(g.segments.size());
}
BENCHMARK(Tessellate)->Unit(benchmark::kMillisecond);

}  // namespace
