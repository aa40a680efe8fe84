// White-box benchmarks of the solver kernel's passes (plugin/src/shape_match_kernel.h), each alone
// over one lattice kept in L1, in cycles per node at the nominal clock (3.5 GHz here; compare
// ratios, not absolute cycles). Where the solver's time goes per pass, at 9×9 nodes (8×8 cells,
// flat passes) and at 33×33 (32×32 cells, the chunked path for BM_ShapeMatchAll, flat here for
// the single passes). docs/PERFORMANCE.md, "Where the solver's time goes".
// Before any #include, as in the library's hot-loop files (see simd.h).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3", "no-trapping-math")
#endif

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "shape_match_kernel.h"
#include "simd.h"

namespace {

using namespace toonamp;
using namespace toonamp::detail;

// One n×n lattice: reference on a 10 px grid, positions bent off it.
struct Lattice {
  std::size_t nx, n;
  ShapeMatcher matcher;
  ShapeBuffers b;
  std::vector<float> x, y, qx, qy, gx, gy;
  explicit Lattice(std::size_t side)
      : nx(side), n(side * side), x(n), y(n), qx(n), qy(n), gx(n), gy(n) {
    matcher.resize(int(nx), int(nx));
    b = ShapeMatcherAccess::buffers(matcher, 1);
    for (std::size_t j = 0; j < nx; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t k = j * nx + i;
        qx[k] = 10.f * float(i), qy[k] = 10.f * float(j);
        x[k] = qx[k] + std::sin(0.3f * float(j)), y[k] = qy[k] + std::cos(0.2f * float(i));
      }
  }
  ShapeNodes nodes() const {
    const std::size_t mid = (nx / 2) * nx + nx / 2;
    return {x.data(), y.data(), qx.data(), qy.data(), x[mid], y[mid], qx[mid], qy[mid]};
  }
};

TOONAMP_CLONES __attribute__((noinline)) void all_passes(Lattice& l) {
  ShapeGoalArrays g{l.gx.data(), l.gy.data()};
  shape_goals<1>(l.b, l.x.data(), l.y.data(), l.qx.data(), l.qy.data(), g);
}
TOONAMP_CLONES __attribute__((noinline)) void centre_pass(Lattice& l) { shape_centre(l.b, l.nodes(), 0, l.n); }
TOONAMP_CLONES __attribute__((noinline)) void xsums6_pass(Lattice& l) { shape_xsums6<1>(l.b, 0, l.n); }
TOONAMP_CLONES __attribute__((noinline)) void xterms_pass(Lattice& l) { shape_xterms_range<1>(l.b, l.nodes(), 0, l.n); }
TOONAMP_CLONES __attribute__((noinline)) void rotations_pass(Lattice& l) { shape_rotations<1>(l.b, 0, l.n); }
TOONAMP_CLONES __attribute__((noinline)) void xsums4_pass(Lattice& l) { shape_xsums4<1>(l.b, 0, l.n); }
TOONAMP_CLONES __attribute__((noinline)) void goal_pass(Lattice& l) {
  ShapeGoalArrays g{l.gx.data(), l.gy.data()};
  shape_goal_pass<1>(l.b, l.nodes(), g, 0, l.n);
}

template <void (*Pass)(Lattice&)>
void BM_ShapePass(benchmark::State& state) {
  Lattice l(std::size_t(state.range(0)));
  all_passes(l);  // every scratch array filled once
  for (auto _ : state) {
    Pass(l);
    benchmark::ClobberMemory();
  }
  state.counters["cycles_per_node"] = benchmark::Counter(double(state.iterations()) * double(l.n) / 3.5e9,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ShapePass<all_passes>)->Name("BM_ShapeMatchAll")->Arg(9)->Arg(33);
BENCHMARK(BM_ShapePass<centre_pass>)->Name("BM_ShapePassCentre")->Arg(9)->Arg(33);
BENCHMARK(BM_ShapePass<xsums6_pass>)->Name("BM_ShapePassXSums6")->Arg(9)->Arg(33);
BENCHMARK(BM_ShapePass<xterms_pass>)->Name("BM_ShapePassXTerms")->Arg(9)->Arg(33);
BENCHMARK(BM_ShapePass<rotations_pass>)->Name("BM_ShapePassRotations")->Arg(9)->Arg(33);
BENCHMARK(BM_ShapePass<xsums4_pass>)->Name("BM_ShapePassXSums4")->Arg(9)->Arg(33);
BENCHMARK(BM_ShapePass<goal_pass>)->Name("BM_ShapePassGoals")->Arg(9)->Arg(33);

// This machine's ceilings in the same run, for the passes above: a load-load-store loop
// (y = a·x + y over 1024 aligned floats in L1) and an arithmetic loop (16 dependent multiplies
// and adds per element, independent across elements: throughput, not latency), in cycles per
// 16 floats (one AVX-512 vector) at the nominal clock.
TOONAMP_CLONES __attribute__((noinline)) void ceiling_axpy(const float* __restrict x, float* __restrict y,
                                                         std::size_t n, float a) {
  x = static_cast<const float*>(__builtin_assume_aligned(x, 64));
  y = static_cast<float*>(__builtin_assume_aligned(y, 64));
  for (std::size_t i = 0; i < n; ++i) y[i] = a * x[i] + y[i];
}
TOONAMP_CLONES __attribute__((noinline)) void ceiling_arith(const float* __restrict x, float* __restrict y,
                                                          std::size_t n, float a) {
  x = static_cast<const float*>(__builtin_assume_aligned(x, 64));
  y = static_cast<float*>(__builtin_assume_aligned(y, 64));
  for (std::size_t i = 0; i < n; ++i) {
    const float v = x[i];
    float u = v * a + 1.f;
    u = u * v + 2.f, u = u * v + 3.f, u = u * v + 4.f, u = u * v + 5.f, u = u * v + 6.f, u = u * v + 7.f;
    y[i] = u * v + 8.f;
  }
}
template <void (*Loop)(const float*, float*, std::size_t, float)>
void BM_Ceiling(benchmark::State& state) {
  constexpr std::size_t kN = 1024;
  struct alignas(64) Block {
    float v[kN];
  };
  std::vector<Block> b(2);
  for (std::size_t i = 0; i < kN; ++i) b[0].v[i] = 1.f + 1e-3f * float(i), b[1].v[i] = 0.5f;
  for (auto _ : state) {
    Loop(b[0].v, b[1].v, kN, 0.999f);
    benchmark::ClobberMemory();
  }
  state.counters["cycles_per_16"] = benchmark::Counter(double(state.iterations()) * double(kN / 16) / 3.5e9,
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Ceiling<ceiling_axpy>)->Name("BM_CeilingLoadLoadStore");
BENCHMARK(BM_Ceiling<ceiling_arith>)->Name("BM_CeilingArithmetic16");

}  // namespace
