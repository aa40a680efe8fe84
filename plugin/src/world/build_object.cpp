// Building an object from its description: the lattice around its box, the node arrays, the
// solid cells, the sprite mesh, the embedding of strokes and sprite, the motion's tables and the
// amplifiers' contexts (world/world_impl.h).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <span>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <string>

#include "../amplifiers/arcs_stage.h"
#include "../numeric.h"
#include "timing.h"
#include "world_impl.h"

namespace toonamp {
namespace {

using detail::Object;

// The node arrays in one block, each padded to whole cache lines, in the order a step first reads
// them; positions, previous positions and outputs start at rest. The targets are the world's,
// shared by the objects of this size (`targets`: two arrays of whole lines).
void lay_out_nodes(Object& o, float* targets) {
  const LatticeGrid& g = o.grid;
  const std::size_t n = o.n();
  const std::size_t stride = detail::whole_lines(n);
  o.tx = {targets, n}, o.ty = {targets + stride, n};
  float* base = detail::assign_on_lines(o.node_block, 10 * stride);
  std::span<float>* arrays[] = {&o.x, &o.y, &o.vx, &o.vy, &o.rest_x, &o.rest_y, &o.prev_x, &o.prev_y, &o.out_x, &o.out_y};
  for (std::size_t k = 0; k < std::size(arrays); ++k) *arrays[k] = {base + k * stride, n};
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const glm::vec2 p = g.rest(i, j);
      o.rest_x[std::size_t(g.index(i, j))] = p.x;
      o.rest_y[std::size_t(g.index(i, j))] = p.y;
    }
  for (auto* v : {&o.x, &o.prev_x, &o.out_x}) std::copy(o.rest_x.begin(), o.rest_x.end(), v->begin());
  for (auto* v : {&o.y, &o.prev_y, &o.out_y}) std::copy(o.rest_y.begin(), o.rest_y.end(), v->begin());
}

// Marks the cell under p solid (points outside clamp to the border cells).
void mark_cell(const LatticeGrid& g, glm::vec2 p, std::span<std::uint8_t> solid) {
  const glm::vec2 q = (p - g.origin) / g.cell_size;
  const int i = std::clamp(int(std::floor(q.x)), 0, g.nx - 2), j = std::clamp(int(std::floor(q.y)), 0, g.ny - 2);
  solid[std::size_t(j * (g.nx - 1) + i)] = 1;
}

// Solid cells: every cell a stroke touches, with its width (samples 0.3 cells apart along each
// segment, and a width's radius to each side).
void mark_stroke_cells(const LatticeGrid& g, std::span<const Stroke> strokes, std::span<std::uint8_t> solid) {
  for (const Stroke& s : strokes)
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const glm::vec2 a = s.points[i].position;
      const glm::vec2 b = i + 1 < s.points.size() ? s.points[i + 1].position : a;
      const float r = std::clamp(s.points[i].width, 0.f, 1e4f) * 0.5f;
      const int steps = std::clamp(int(glm::length(b - a) / (0.3f * g.cell_size)) + 1, 1, 100000);
      for (int k = 0; k <= steps; ++k) {
        const glm::vec2 p = a + (float(k) / float(steps)) * (b - a);
        mark_cell(g, p, solid);
        if (r > 0.f) {
          mark_cell(g, p + glm::vec2(r, 0.f), solid), mark_cell(g, p - glm::vec2(r, 0.f), solid);
          mark_cell(g, p + glm::vec2(0.f, r), solid), mark_cell(g, p - glm::vec2(0.f, r), solid);
        }
      }
    }
}

// The strokes' points embedded in the lattice, stroke k at [stroke_offset[k], stroke_offset[k+1]).
void embed_strokes(Object& o) {
  std::pmr::vector<glm::vec2> points(o.memory());
  o.stroke_offset.push_back(0);
  for (const Stroke& s : o.strokes) {
    for (const StrokePoint& p : s.points) points.push_back(p.position);
    o.stroke_offset.push_back(points.size());
  }
  embed_points(o.grid, points, o.stroke_embedding);
  o.stroke_out.resize(points.size());
}

// The sprite's (columns+1)×(rows+1) mesh with its texture coordinates, embedded; the cells it
// covers are solid.
void build_sprite_mesh(Object& o) {
  std::pmr::vector<glm::vec2> points(o.memory());
  if (o.sprite) {
    const LatticeGrid& g = o.grid;
    SpriteDesc& sprite = *o.sprite;
    const int cols = std::clamp(sprite.columns, 1, 64), rows = std::clamp(sprite.rows, 1, 64);
    sprite.columns = cols;
    sprite.rows = rows;
    const glm::vec2 a = glm::min(sprite.min, sprite.max), b = glm::max(sprite.min, sprite.max);
    for (int j = 0; j <= rows; ++j)
      for (int i = 0; i <= cols; ++i) {
        const glm::vec2 uv{float(i) / float(cols), float(j) / float(rows)};
        points.push_back(a + uv * (b - a));
        o.sprite_uv.push_back(uv);
      }
    for (int j = 0; j + 1 < g.ny; ++j)
      for (int i = 0; i + 1 < g.nx; ++i) {
        const glm::vec2 c0 = g.rest(i, j), c1 = g.rest(i + 1, j + 1);
        if (c1.x > a.x && c0.x < b.x && c1.y > a.y && c0.y < b.y) o.solid[std::size_t(j * (g.nx - 1) + i)] = 1;
      }
  }
  embed_points(o.grid, points, o.sprite_embedding);
  o.sprite_out.resize(points.size());
}

// The cells strokes and sprite are embedded in, sorted, each once (the outputs deform only those).
void collect_used_cells(Object& o) {
  o.used_cells = used_cells(o.stroke_embedding, o.memory());
  for (std::uint32_t c : used_cells(o.sprite_embedding, o.memory())) o.used_cells.push_back(c);
  std::sort(o.used_cells.begin(), o.used_cells.end());
  o.used_cells.erase(std::unique(o.used_cells.begin(), o.used_cells.end()), o.used_cells.end());
}

}  // namespace

Status World::Impl::box(const ObjectDesc& desc, glm::vec2& lo, glm::vec2& hi) {
  lo = glm::vec2(1e30f), hi = glm::vec2(-1e30f);
  bool any = false;
  for (std::size_t s = 0; s < desc.strokes.size(); ++s)
    for (std::size_t i = 0; i < desc.strokes[s].points.size(); ++i) {
      const StrokePoint& p = desc.strokes[s].points[i];
      if (!detail::finite(p.position) || !std::isfinite(p.width))
        return {StatusCode::kInvalidArgument, "ObjectDesc.strokes[" + std::to_string(s) + "].points[" +
                                                  std::to_string(i) + "] is not finite"};
      const float r = std::clamp(p.width, 0.f, 1e4f) * 0.5f;
      lo = glm::min(lo, p.position - r);
      hi = glm::max(hi, p.position + r);
      any = true;
    }
  if (desc.sprite) {
    if (!detail::finite(desc.sprite->min) || !detail::finite(desc.sprite->max))
      return {StatusCode::kInvalidArgument, "ObjectDesc.sprite rectangle is not finite"};
    lo = glm::min(lo, glm::min(desc.sprite->min, desc.sprite->max));
    hi = glm::max(hi, glm::max(desc.sprite->min, desc.sprite->max));
    any = true;
  }
  if (!any) lo = hi = glm::vec2(0.f);
  if (!detail::finite(lo) || !detail::finite(hi) || glm::length(hi - lo) > 1e7f)
    return {StatusCode::kInvalidArgument, "ObjectDesc: the strokes' box is too large (over 1e7 px)"};
  return {};
}

ShapeMatcher* World::Impl::matcher_for(const LatticeGrid& g) {
  for (const auto& m : matchers)
    if (m->nx() == g.nx && m->ny() == g.ny) return m.get();
  auto m = detail::make_in<ShapeMatcher>(mem(), mem());
  m->resize(g.nx, g.ny);
  matchers.push_back(std::move(m));
  return matchers.back().get();
}

const World::Impl::SizeTables& World::Impl::tables_for(const LatticeGrid& g) {
  for (const SizeTables& t : size_tables)
    if (t.nx == g.nx && t.ny == g.ny) return t;
  const std::size_t n = std::size_t(g.node_count());
  auto valid = detail::make_in<std::pmr::vector<float>>(mem(), n, 0.f, mem());
  for (int j = 0; j + 1 < g.ny; ++j)
    for (int i = 0; i + 1 < g.nx; ++i) (*valid)[std::size_t(g.index(i, j))] = 1.f;
  auto targets = detail::make_in<std::pmr::vector<float>>(mem(), mem());
  detail::assign_on_lines(*targets, 2 * detail::whole_lines(n));
  size_tables.push_back({g.nx, g.ny, std::move(valid), std::move(targets)});
  return size_tables.back();
}

Status World::Impl::build(const ObjectDesc& desc, glm::vec2 lo, glm::vec2 hi, Object& o) {
  o.strokes.reserve(desc.strokes.size());
  for (const Stroke& s : desc.strokes) o.strokes.push_back(detail::stroke_in(mem())), o.strokes.back() = s;
  o.sprite = desc.sprite;
  o.motion = desc.motion;
  o.solver = desc.solver;
  o.grid = make_lattice_grid(lo, hi, desc.lattice);
  o.size = std::max({hi.x - lo.x, hi.y - lo.y, 1.f});
  const LatticeGrid& g = o.grid;
  const std::size_t n = o.n();
  if (Status s = detail::bake_motion(desc.motion, g.centre(), o.baked, mem()); !s) return s;
  if (desc.amplifiers.arcs.enabled) arcs::prepare_path(g, o.baked);  // (else when arcs is switched on)

  const SizeTables& shared = tables_for(g);
  lay_out_nodes(o, detail::cache_line_start(*shared.targets));
  o.cell_valid = shared.cell_valid->data();
  o.roles.assign(n, NodeRole::kPassive);
  o.roles_eff.assign(n, NodeRole::kPassive);
  if (release_scratch.size() < 2 * n) release_scratch.resize(2 * n);
  if (coeff_scratch.size() < std::size_t(g.cell_count()) * 8) coeff_scratch.resize(std::size_t(g.cell_count()) * 8);
  o.line_out.resize(std::size_t(g.nx));
  if (o.driven()) make_history(o);
  o.centre = o.centre_prev = g.centre();
  o.driven_velocity = glm::vec2(0.f);

  o.solid.assign(std::size_t(g.cell_count()), 0);
  mark_stroke_cells(g, o.strokes, o.solid);
  embed_strokes(o);
  build_sprite_mesh(o);
  collect_used_cells(o);
  record_path(o);
  if (o.driven()) o.driven_from = o.driven_to = o.driven_now = Rigid2{};
  apply_amplifiers(o, desc.amplifiers);
  return {};
}

void World::Impl::make_history(Object& o) {
  if (!o.history.empty()) return;
  o.history.assign(detail::kHistory, o.grid.centre());
  o.history_arc.assign(detail::kHistory, 0.f);
}

void World::Impl::record_path(Object& o) {
  o.path_out.clear();
  if (!o.recorded()) return;
  o.path_out.reserve(detail::BakedMotion::kSamples);
  for (int k = 0; k < detail::BakedMotion::kSamples; ++k)
    o.path_out.push_back(detail::centre_at(o.baked, float(k) / float(detail::BakedMotion::kSamples - 1)));
}

detail::TimingHold World::Impl::share_timing(const TimingTable& table) {
  detail::SharedTiming* idle = nullptr;
  for (const auto& t : timings) {
    if (t->users > 0 && std::memcmp(&t->table, &table, sizeof table) == 0) return detail::TimingHold(t.get());
    if (t->users == 0 && !idle) idle = t.get();
  }
  if (!idle) {
    timings.reserve(timings.size() + 1);  // (room first: a refusal leaves no table without a place)
    timings.push_back(detail::make_in<detail::SharedTiming>(mem()));
    idle = timings.back().get();
  }
  idle->table = table;
  return detail::TimingHold(idle);
}

void World::Impl::fit_timing(Object& o) {
  if (o.amps.slow_in_out.enabled && o.recorded()) {
    // (From the kept copy: sorting unsorted knots takes scratch from their memory, the world's.)
    o.slow_table = share_timing(slow_in_out::bake(o.amps.slow_in_out));
    o.baked.recorded.clear(), o.baked.recorded.shrink_to_fit();
    return;
  }
  o.slow_table = {};
  if (o.recorded() && o.baked.recorded.empty()) {  // the same table as before: the same motion baked
    detail::BakedMotion again(mem());
    if (detail::bake_motion(o.motion, o.grid.centre(), again, mem())) o.baked.recorded = std::move(again.recorded);
  }
}

void World::Impl::apply_amplifiers(Object& o, const AmplifierSettings& a) {
  const float u = o.u;
  const bool in_anticipation = o.recorded() && detail::timing_at(o, float(o.phase)).pull > 0.f;
  // An amplifier's room is made the first time it is on (and grows with its settings), and stays
  // when it is switched off, so switching back and forth allocates once (slow-in/out's timing
  // aside: fit_timing). Room first: a resource that refuses leaves every array consistent.
  if (a.follow_through.enabled && o.follow.nodes() == 0) o.follow.resize(o.grid, matcher_for(o.grid), o.cell_valid);
  if (a.arcs.enabled && o.recorded()) arcs::prepare_path(o.grid, o.baked);
  if (a.staging.enabled) {
    if (o.staging.capacity == 0) staging::prepare(o.grid, o.solid, o.staging, &staging_order);
    staging::reserve(a.staging, o.staging);
    const std::size_t points = staging::max_trail_points(a.staging), trails = staging::max_trails(a.staging);
    if (o.trail_points.size() < points) o.trail_points.resize(points);
    if (o.trails_out.size() < trails) o.trails_out.resize(trails);
  }
  o.amps = a;
  fit_timing(o);
  squash_stretch::prepare(o.amps.squash_stretch, o.squash);
  anticipation::prepare(o.amps.anticipation, o.grid, o.anticipation);
  // Keep the object where it is on its path: only the speed from here on changes.
  if (o.recorded() && !in_anticipation && o.stepped) o.phase = detail::phase_for(o, u);
}

}  // namespace toonamp
