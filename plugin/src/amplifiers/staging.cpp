// Staging: motion trails from the solid boundary facing away from the motion
// (paper "IMPLEMENTATION", Fig. 18: solid cells, boundary grid points as sources, positions stored
// over time-frames; thickness, position and length randomised).

#include "toonamp/amplifiers/staging.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "../numeric.h"
#include "../simd.h"

namespace toonamp::staging {
namespace {

// xorshift32: small, seeded, the same on every platform.
float next(std::uint32_t& s) {
  s ^= s << 13;
  s ^= s >> 17;
  s ^= s << 5;
  return float(s >> 8) / float(1u << 24);
}

int clamp_density(const StagingSettings& s) { return std::clamp(s.density, 1, kMaxTrails); }

// The history is time-major: one step's points of every slot side by side, so a step writes one
// cache line instead of one per trail.
std::size_t slot_at(const StagingContext& ctx, int time, int slot) {
  return std::size_t(time) * std::size_t(ctx.slots) + std::size_t(slot);
}
int clamp_length(const StagingSettings& s) { return std::clamp(s.length, 2, kMaxTrailLength); }

// A boundary node's outward direction is a sum of up to four (±1, ±1): (ox, oy) in [−4, 4]², kept
// as the code 9·(ox + 4) + (oy + 4); its normal is one of these 81.
constexpr int kFacings = 81;
std::uint8_t facing_code(glm::vec2 out) { return std::uint8_t(9 * (int(out.x) + 4) + (int(out.y) + 4)); }
const std::array<glm::vec2, kFacings>& facing_normals() {
  static const std::array<glm::vec2, kFacings> normals = [] {
    std::array<glm::vec2, kFacings> n{};
    for (int c = 0; c < kFacings; ++c)
      n[std::size_t(c)] = detail::safe_normalize(glm::vec2(float(c / 9 - 4), float(c % 9 - 4)), glm::vec2(1.f, 0.f));
    return n;
  }();
  return normals;
}

}  // namespace

void prepare(const LatticeGrid& g, std::span<const std::uint8_t> solid, StagingContext& ctx,
             std::pmr::vector<std::uint64_t>* shared_order) {
  ctx.boundary.clear();
  ctx.facing.clear();
  const auto is_solid = [&](int ci, int cj) {
    return ci >= 0 && cj >= 0 && ci < g.nx - 1 && cj < g.ny - 1 &&
           solid[std::size_t(cj * (g.nx - 1) + ci)] != 0;
  };
  // Whether node (i, j) is on the solid boundary, and its outward direction (unnormalised).
  const auto on_boundary = [&](int i, int j, glm::vec2& out) {
    bool touches_solid = false;
    out = glm::vec2(0.f);
    for (int dj = -1; dj <= 0; ++dj)
      for (int di = -1; di <= 0; ++di) {
        const int ci = i + di, cj = j + dj;
        // Direction from the cell's centre to the node.
        const glm::vec2 d{di == 0 ? -1.f : 1.f, dj == 0 ? -1.f : 1.f};
        if (is_solid(ci, cj)) touches_solid = true;
        else out -= d;  // toward the empty side
      }
    return touches_solid && out != glm::vec2(0.f);
  };
  // Counted first, so the arrays hold exactly the boundary (they are kept for the object's life).
  std::size_t count = 0;
  glm::vec2 out;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) count += on_boundary(i, j, out) ? 1 : 0;
  ctx.boundary.reserve(count);
  ctx.facing.reserve(count);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      if (on_boundary(i, j, out)) {
        ctx.boundary.push_back(g.index(i, j));
        ctx.facing.push_back(facing_code(out));
      }
  ctx.shared_order = shared_order;
  if (shared_order) {
    if (shared_order->size() < count) shared_order->resize(count);
    ctx.order.clear(), ctx.order.shrink_to_fit();
  } else {
    ctx.order.assign(count, 0);
  }
  const std::size_t slots = std::size_t(ctx.slots);
  ctx.source.assign(slots, -1);
  ctx.slot_width.assign(slots, 0.f);
  ctx.slot_offset.assign(slots, 0.f);
  ctx.slot_length.assign(slots, 1.f);
  ctx.count.assign(slots, 0);
  ctx.selections = 0;
}

void reserve(const StagingSettings& settings, StagingContext& ctx) {
  const int cap = clamp_length(settings) + 1;
  const int slots = std::max(ctx.slots, clamp_density(settings));
  if (ctx.source.size() < std::size_t(slots)) {  // new slots: no source, nothing recorded
    ctx.source.resize(std::size_t(slots), -1);
    ctx.slot_width.resize(std::size_t(slots), 0.f);
    ctx.slot_offset.resize(std::size_t(slots), 0.f);
    ctx.slot_length.resize(std::size_t(slots), 1.f);
    ctx.count.resize(std::size_t(slots), 0);
  }
  if (cap > ctx.capacity) {
    ctx.history.assign(std::size_t(slots) * std::size_t(cap), glm::vec2(0.f));
    ctx.capacity = cap;
    ctx.slots = slots;
    ctx.head = 0;
    std::fill(ctx.count.begin(), ctx.count.end(), 0);
  } else if (slots > ctx.slots) {
    // More trails than the ring holds: widen each step's row, keeping every recorded point.
    std::pmr::vector<glm::vec2> wider(std::size_t(slots) * std::size_t(ctx.capacity), glm::vec2(0.f),
                                      ctx.history.get_allocator());
    for (int t = 0; t < ctx.capacity; ++t)
      std::copy_n(ctx.history.begin() + std::ptrdiff_t(slot_at(ctx, t, 0)), ctx.slots,
                  wider.begin() + std::ptrdiff_t(std::size_t(t) * std::size_t(slots)));
    ctx.history = std::move(wider);
    ctx.slots = slots;
  }
}

std::size_t max_trails(const StagingSettings& settings) { return std::size_t(clamp_density(settings)); }
std::size_t max_trail_points(const StagingSettings& settings) {
  return max_trails(settings) * std::size_t(clamp_length(settings) + 1);
}

TOONAMP_HOT void record(const StagingSettings& settings, const LatticeGrid& g, std::span<const float> x,
            std::span<const float> y, const Rigid2& frame, glm::vec2 tangent, float speed,
            StagingContext& ctx) {
  if (!settings.enabled || ctx.capacity == 0 || ctx.boundary.empty()) {
    ctx.visible = false;
    return;
  }
  const int density = std::min(clamp_density(settings), ctx.slots);  // (reserve() makes room for all)
  const float jitter = std::isfinite(settings.jitter) ? std::clamp(settings.jitter, 0.f, 1.f) : 0.f;
  const glm::vec2 dir = detail::safe_normalize(tangent, glm::vec2(1.f, 0.f));
  const bool turned = dir.x * ctx.chosen_for.x + dir.y * ctx.chosen_for.y < 0.866f;
  if (ctx.selections == 0 || turned || ctx.chosen_density != density || ctx.chosen_seed != settings.seed) {
    // Candidates: boundary nodes whose outward normal faces away from the motion, ordered across
    // the motion so the trails spread over the object's back. Each is its position across the
    // motion (the float's bits made to order as integers) above its index, so sorting these
    // orders by position, ties in candidate order (as a stable sort would), with no allocation.
    std::size_t m = 0;
    std::pmr::vector<std::uint64_t>& order = ctx.shared_order ? *ctx.shared_order : ctx.order;
    const glm::vec2 across{-dir.y, dir.x};
    const auto candidate = [&](std::size_t k) {
      const std::size_t node = std::size_t(ctx.boundary[k]);
      const float key = x[node] * across.x + y[node] * across.y + 0.f;  // −0 → +0: equal keys stay ties
      std::uint32_t u;
      std::memcpy(&u, &key, sizeof u);
      u = (u & 0x80000000u) ? ~u : (u | 0x80000000u);
      order[m++] = (std::uint64_t(u) << 32) | std::uint32_t(k);
    };
    const detail::Transform turn(frame);
    const std::array<glm::vec2, kFacings>& normals = facing_normals();
    for (std::size_t k = 0; k < ctx.boundary.size(); ++k) {
      const glm::vec2 nrm = turn.rotate(normals[ctx.facing[k]]);
      if (nrm.x * dir.x + nrm.y * dir.y < -0.2f) candidate(k);
    }
    if (m == 0)  // nothing faces away (a one-cell object): use every boundary node
      for (std::size_t k = 0; k < ctx.boundary.size(); ++k) candidate(k);
    std::sort(order.begin(), order.begin() + std::ptrdiff_t(m));
    ctx.rng = settings.seed * 2654435761u + ctx.selections * 40503u + 1u;
    if (ctx.rng == 0) ctx.rng = 1;
    for (int s = 0; s < ctx.slots; ++s) {
      int src = -1;
      if (s < density) {
        const float pos = (float(s) + 0.5f + jitter * (next(ctx.rng) - 0.5f)) / float(density);
        const std::size_t idx = std::min(m - 1, std::size_t(std::clamp(pos, 0.f, 1.f) * float(m)));
        src = ctx.boundary[std::size_t(order[idx] & 0xffffffffu)];
        ctx.slot_width[std::size_t(s)] = 1.f + jitter * (next(ctx.rng) - 0.5f) * 2.f;
        ctx.slot_offset[std::size_t(s)] = jitter * (next(ctx.rng) - 0.5f) * g.cell_size;
        ctx.slot_length[std::size_t(s)] = 1.f - 0.5f * jitter * next(ctx.rng);
      }
      if (src != ctx.source[std::size_t(s)]) ctx.count[std::size_t(s)] = 0;
      ctx.source[std::size_t(s)] = src;
    }
    ctx.chosen_for = dir;
    ctx.chosen_density = density;
    ctx.chosen_seed = settings.seed;
    ++ctx.selections;
  }
  ctx.head = (ctx.head + 1) % ctx.capacity;
  for (int s = 0; s < density; ++s) {
    const int src = ctx.source[std::size_t(s)];
    if (src < 0) continue;
    ctx.history[slot_at(ctx, ctx.head, s)] =
        glm::vec2(x[std::size_t(src)], y[std::size_t(src)]);
    ctx.count[std::size_t(s)] = std::min(ctx.count[std::size_t(s)] + 1, ctx.capacity);
  }
  const float threshold = std::isfinite(settings.threshold) ? settings.threshold : 0.f;
  ctx.visible = std::isfinite(speed) && speed > threshold;
}

void shift(StagingContext& ctx, const Rigid2& delta) {
  // Only what collect() can still read: each slot's recorded points.
  const detail::Transform move(delta);
  const int cap = ctx.capacity;
  for (std::size_t s = 0; s < ctx.count.size() && cap > 0; ++s)
    for (int k = 0; k < ctx.count[s]; ++k) {
      glm::vec2& p = ctx.history[slot_at(ctx, (ctx.head - k + cap) % cap, int(s))];
      p = move(p);
    }
}

void clear(StagingContext& ctx) {
  std::fill(ctx.count.begin(), ctx.count.end(), 0);
  ctx.visible = false;
}

TOONAMP_HOT int collect(const StagingSettings& settings, const StagingContext& ctx, glm::vec2 tangent,
            std::span<glm::vec2> points, std::span<Trail> trails) {
  if (!settings.enabled || !ctx.visible || ctx.capacity == 0) return 0;
  const int density = std::min(clamp_density(settings), ctx.slots);
  const int length = clamp_length(settings);
  const float width = std::isfinite(settings.width) ? std::max(settings.width, 0.f) : 3.f;
  const glm::vec2 dir = detail::safe_normalize(tangent, glm::vec2(1.f, 0.f));
  const glm::vec2 across{-dir.y, dir.x};
  std::size_t used = 0;
  int written = 0;
  for (int s = 0; s < density && written < int(trails.size()); ++s) {
    const int src = ctx.source[std::size_t(s)];
    const int have = ctx.count[std::size_t(s)];
    if (src < 0 || have < 2) continue;
    const int len = std::clamp(int(std::lround(float(length + 1) * ctx.slot_length[std::size_t(s)])), 2, have);
    if (used + std::size_t(len) > points.size()) break;
    const glm::vec2 off = ctx.slot_offset[std::size_t(s)] * across;
    for (int k = 0; k < len; ++k) {
      const int at = (ctx.head - k + ctx.capacity) % ctx.capacity;
      points[used + std::size_t(k)] = ctx.history[slot_at(ctx, at, s)] + off;
    }
    trails[std::size_t(written++)] = Trail{points.subspan(used, std::size_t(len)), width * ctx.slot_width[std::size_t(s)]};
    used += std::size_t(len);
  }
  return written;
}

}  // namespace toonamp::staging
