// The World's API (toonamp/world.h): its slots, the settings and inputs, the clock of step(), and
// the readers. What it hands off (building an object, stepping it, writing its outputs) lives in
// world/, each job in its file (world/world_impl.h).
#include "toonamp/world.h"

#include "toonamp/memory.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>

#include "amplifiers/arcs_stage.h"
#include "numeric.h"
#include "simd.h"
#include "world/prefetch.h"
#include "world/world_impl.h"

namespace toonamp {
namespace {

using detail::Object;

bool finite_frame(const Rigid2& f) {
  return std::isfinite(f.angle) && std::isfinite(f.translation.x) && std::isfinite(f.translation.y);
}

}  // namespace

ObjectId World::Impl::place(ObjectPtr o) {
  // Room first, so a resource that refuses leaves the world as it was.
  const std::size_t room = slots.size() + (free_slots.empty() ? 1 : 0);
  const auto make_room = [room](auto& v) {
    if (v.capacity() < room) v.reserve(std::max(room, 2 * v.capacity()));
  };
  make_room(order), make_room(order_scratch);
  std::uint32_t index;
  if (!free_slots.empty()) {
    index = free_slots.back();
    free_slots.pop_back();
    o->generation = slots[index]->generation + 1;
    if (o->generation == 0) o->generation = 1;
    slots[index] = std::move(o);
  } else {
    index = std::uint32_t(slots.size());
    o->generation = 1;
    slots.push_back(std::move(o));
  }
  Object& placed = *slots[index];
  placed.alive = true;
  write_outputs(placed, 1.f);
  rebuild_order();
  return ObjectId{index, placed.generation};
}

void World::Impl::rebuild_order() {
  order.clear();
  auto& depth = order_scratch;  // (room for every slot: no allocation)
  depth.clear();
  for (std::uint32_t i = 0; i < slots.size(); ++i) {
    const Object* o = slots[i].get();
    if (!o || !o->alive) continue;
    int d = 0;
    for (const Object* p = get(o->parent); p && d <= int(slots.size()); p = get(p->parent)) ++d;
    depth.push_back({d, i});
  }
  std::sort(depth.begin(), depth.end());
  for (const auto& [d, i] : depth) order.push_back({i, slots[i]->generation});
}

// ---------------------------------------------------------------------------------------------
// World API.

World::Impl::Impl(const WorldSettings& s)
    : memory(s.memory ? s.memory : huge_page_memory()), settings(s) {}

World::Impl* World::Impl::make(const WorldSettings& settings) {
  std::pmr::memory_resource* from = settings.memory ? settings.memory : huge_page_memory();
  return detail::make_in<Impl>(from, settings).release();
}

void World::Impl::destroy(Impl* impl) {
  std::pmr::memory_resource* from = impl->memory.upstream();
  impl->~Impl();
  from->deallocate(impl, sizeof(Impl), alignof(Impl));
}

World::World(WorldSettings settings) {
  if (!std::isfinite(settings.fixed_dt)) settings.fixed_dt = 1.f / 120.f;
  settings.fixed_dt = std::clamp(settings.fixed_dt, 1.f / 1000.f, 1.f / 15.f);
  settings.max_substeps = std::clamp(settings.max_substeps, 1, 1000);
  impl_ = Impl::make(settings);
}
World::~World() { Impl::destroy(impl_); }
World::World(World&& other) noexcept : impl_(other.impl_) { other.impl_ = Impl::make(impl_->settings); }
World& World::operator=(World&& other) noexcept {
  std::swap(impl_, other.impl_);
  return *this;
}

Status World::create_object(const ObjectDesc& desc, ObjectId& out) {
  glm::vec2 lo, hi;
  if (Status s = World::Impl::box(desc, lo, hi); !s) return s;
  auto o = impl_->new_object();
  if (Status s = impl_->build(desc, lo, hi, *o); !s) return s;
  out = impl_->place(std::move(o));
  return {};
}

Status World::destroy_object(ObjectId id) {
  Object* o = impl_->get(id);
  if (!o) return {StatusCode::kNotFound, "destroy_object: the handle names no live object"};
  // What this allocates first (an empty object for the slot, room in the free list): a resource
  // that refuses leaves the object as it was.
  auto empty = impl_->new_object();
  if (impl_->free_slots.capacity() < impl_->slots.size()) impl_->free_slots.reserve(impl_->slots.size());
  o->alive = false;
  // Free its memory now; keep the slot's generation.
  const std::uint32_t gen = o->generation;
  impl_->slots[id.index] = std::move(empty);
  impl_->slots[id.index]->generation = gen;
  impl_->free_slots.push_back(id.index);
  for (auto& s : impl_->slots)
    if (s && s->alive && s->parent == id) s->parent = {}, s->parent_node = -1;
  impl_->rebuild_order();
  return {};
}

bool World::valid(ObjectId id) const { return impl_->get(id) != nullptr; }
std::span<const ObjectId> World::objects() const { return impl_->order; }

namespace {
Status not_found(const char* what) {
  return {StatusCode::kNotFound, std::string(what) + ": the handle names no live object"};
}
}  // namespace

Status World::set_motion(ObjectId id, const Motion& motion) {
  Object* o = impl_->get(id);
  if (!o) return not_found("set_motion");
  detail::BakedMotion baked(impl_->mem());
  if (Status s = detail::bake_motion(motion, o->grid.centre(), baked, impl_->mem()); !s) return s;
  if (o->amps.arcs.enabled) arcs::prepare_path(o->grid, baked);  // (else when arcs is switched on)
  const bool was_driven = o->driven();
  o->motion = motion;
  if (baked.kind == MotionKind::kDriven) World::Impl::make_history(*o);
  o->baked = std::move(baked);
  impl_->fit_timing(*o);  // (slow-in/out times recorded motions only: its table may be due now)
  World::Impl::record_path(*o);
  if (o->driven() && !was_driven) o->driven_from = o->driven_to = o->driven_now = Rigid2{};
  return {};
}

Status World::set_amplifiers(ObjectId id, const AmplifierSettings& settings) {
  Object* o = impl_->get(id);
  if (!o) return not_found("set_amplifiers");
  impl_->apply_amplifiers(*o, settings);
  return {};
}

Status World::set_solver(ObjectId id, const SolverSettings& settings) {
  Object* o = impl_->get(id);
  if (!o) return not_found("set_solver");
  o->solver = settings;
  return {};
}

Status World::paint_roles(ObjectId id, std::span<const glm::vec2> polygon, NodeRole role) {
  Object* o = impl_->get(id);
  if (!o) return not_found("paint_roles");
  o->roles_dirty = true;
  return toonamp::paint_roles(o->grid, polygon, role, o->roles);
}

Status World::paint_roles(ObjectId id, const RoleMask& mask, NodeRole role) {
  Object* o = impl_->get(id);
  if (!o) return not_found("paint_roles");
  o->roles_dirty = true;
  return toonamp::paint_roles(o->grid, mask, role, o->roles);
}

Status World::set_roles(ObjectId id, std::span<const NodeRole> roles) {
  Object* o = impl_->get(id);
  if (!o) return not_found("set_roles");
  if (roles.size() != o->roles.size())
    return {StatusCode::kInvalidArgument, "set_roles: got " + std::to_string(roles.size()) + " roles for " +
                                              std::to_string(o->roles.size()) + " nodes"};
  for (std::size_t i = 0; i < roles.size(); ++i)
    if (std::uint8_t(roles[i]) > 2)
      return {StatusCode::kInvalidArgument, "set_roles: role " + std::to_string(i) + " is not a NodeRole"};
  std::copy(roles.begin(), roles.end(), o->roles.begin());
  o->roles_dirty = true;
  return {};
}

namespace {
// The game takes over an object: its motion becomes kDriven (a no-op if it is already).
Status become_driven(World& w, ObjectId id, const detail::Object& o) {
  if (o.driven()) return {};
  Motion m;
  m.kind = MotionKind::kDriven;
  return w.set_motion(id, m);
}
}  // namespace

Status World::set_transform(ObjectId id, const Rigid2& transform) {
  Object* o = impl_->get(id);
  if (!o) return not_found("set_transform");
  if (!finite_frame(transform)) return {StatusCode::kInvalidArgument, "set_transform: the transform is not finite"};
  if (Status s = become_driven(*this, id, *o); !s) return s;
  // Kept as the game gave it (rotation about the rest centre), for the time the next step()
  // takes the clock to; the internal steps place the object at the game's transform at their
  // own time (world/step.cpp), the outputs exactly at it (world/outputs.cpp).
  o->driven_next = transform;
  o->driven_fresh = true;
  if (!o->stepped) {
    o->driven_before = o->driven_from = o->driven_to = transform;
    o->driven_now = about_pivot(transform.angle, o->grid.centre(), transform.translation);
  }
  return {};
}

Status World::teleport(ObjectId id, const Rigid2& transform) {
  Object* o = impl_->get(id);
  if (!o) return not_found("teleport");
  if (!finite_frame(transform)) return {StatusCode::kInvalidArgument, "teleport: the transform is not finite"};
  if (Status s = become_driven(*this, id, *o); !s) return s;
  impl_->jump_to(*o, transform);
  return {};
}

Status World::reset(ObjectId id) {
  Object* o = impl_->get(id);
  if (!o) return not_found("reset");
  impl_->rest_in_place(*o);
  return {};
}

Status World::impact(ObjectId id, glm::vec2 normal, float speed) {
  Object* o = impl_->get(id);
  if (!o) return not_found("impact");
  if (!detail::finite(normal) || !std::isfinite(speed))
    return {StatusCode::kInvalidArgument, "impact: the normal and the speed must be finite"};
  if (!(glm::length(normal) > 1e-6f))
    return {StatusCode::kInvalidArgument, "impact: the normal is zero; give the direction away from what was hit"};
  const ImpactSettings& settings = o->amps.impact;
  if (!settings.enabled || impact::squash_for(settings, speed) <= 0.f) return {};
  // How far the rest shape reaches from its centre toward what it hit: the side that touched
  // stays where it is while the rest squashes onto it.
  const glm::vec2 n = glm::normalize(normal);
  const glm::vec2 toward = rotate(Rigid2{-o->placed_now.angle, {}}, -n);
  const glm::vec2 c = o->grid.centre();
  float reach = 0.f;
  bool any = false;
  for (const Stroke& s : o->strokes)
    for (const StrokePoint& p : s.points) {
      reach = std::max(reach, glm::dot(p.position - c, toward) + 0.5f * std::max(p.width, 0.f));
      any = true;
    }
  if (o->sprite)
    for (const glm::vec2 corner : {o->sprite->min, o->sprite->max, glm::vec2(o->sprite->min.x, o->sprite->max.y),
                                   glm::vec2(o->sprite->max.x, o->sprite->min.y)}) {
      reach = std::max(reach, glm::dot(corner - c, toward));
      any = true;
    }
  if (!any) reach = 0.5f * o->size;
  impact::trigger(settings, o->impact, n, speed, reach);
  ++impl_->stats.impacts;
  return {};
}

Status World::anticipate(ObjectId id, glm::vec2 direction, float duration, float turn) {
  Object* o = impl_->get(id);
  if (!o) return not_found("anticipate");
  if (!detail::finite(direction) || !std::isfinite(duration) || !std::isfinite(turn))
    return {StatusCode::kInvalidArgument, "anticipate: direction, duration and turn must be finite"};
  anticipation::trigger(o->anticipation, direction, turn, duration);
  return {};
}

Status World::set_parent(ObjectId child, ObjectId parent) {
  Object* c = impl_->get(child);
  Object* p = impl_->get(parent);
  if (!c) return not_found("set_parent (child)");
  if (!p) return not_found("set_parent (parent)");
  if (child == parent) return {StatusCode::kCycle, "set_parent: an object cannot be its own parent"};
  for (const Object* a = p; a; a = impl_->get(a->parent))
    if (a == c)
      return {StatusCode::kCycle, "set_parent: object " + std::to_string(parent.index) + " is a descendant of " +
                                      std::to_string(child.index) + "; linking would make a cycle"};
  c->parent = parent;
  c->parent_node = secondary_motion::nearest_node(p->grid, c->grid.centre());
  impl_->rebuild_order();
  return {};
}

Status World::clear_parent(ObjectId child) {
  Object* c = impl_->get(child);
  if (!c) return not_found("clear_parent");
  c->parent = {};
  c->parent_node = -1;
  impl_->rebuild_order();
  return {};
}

// A driven object's transforms for this step() call: the one the game gave since the last call
// is for the clock's new time, the one before for its time; without a new one the last holds
// from now on. A jump further than teleport_distance object sizes is a teleport, not a sweep.
TOONAMP_HOT void World::Impl::take_sample(Object& o) {
  o.driven_before = o.driven_from;
  o.driven_before_time = o.driven_from_time;
  o.driven_from = o.driven_to;
  o.driven_from_time = o.driven_to_time;
  o.driven_to_time = clock;
  if (!o.driven_fresh) {
    o.driven_before = o.driven_from;
    o.driven_before_time = o.driven_from_time = clock;
    return;
  }
  o.driven_fresh = false;
  o.driven_to = o.driven_next;
  const float limit = settings.teleport_distance * o.size;
  if (o.stepped && limit > 0.f && glm::length(o.driven_to.translation - o.driven_from.translation) > limit)
    jump_to(o, o.driven_to);
}

TOONAMP_HOT void World::step(float dt) {
  Impl& w = *impl_;
  if (!std::isfinite(dt) || dt < 0.f) dt = 0.f;
  const double h = w.h();
  // The clock is the time the caller asked for; the simulation runs ahead of it to the first
  // internal step at or after it, and the outputs interpolate back to the clock exactly.
  w.clock += double(dt);
  const double ahead = double(w.stats.internal_steps) * h;
  long long due = (long long)std::ceil((w.clock - ahead) / h - 1e-6);
  due = std::max(due, 0LL);
  const int steps = int(std::min<long long>(due, w.settings.max_substeps));
  if (due > steps) w.stats.dropped_steps += std::uint64_t(due - steps);
  // Where this call will end: between two internal steps (alpha < 1), the outputs need the state
  // before the last one; at a step (alpha = 1) they are the state itself, and so until the next
  // step, since the clock only moves on.
  const double sim = double(w.stats.internal_steps + std::uint64_t(steps)) * h;
  if (due > steps) w.clock = sim;  // the excess time is dropped
  const bool between = 1.0 - (sim - w.clock) / h < 1.0;
  const float alpha = float(std::clamp(1.0 - (sim - w.clock) / h, 0.0, 1.0));
  // After its last internal step an object's outputs are due and its driven transform is reached:
  // marked there, while the object is in the cache, rather than in two more passes over them all.
  const auto done = [alpha](Object& o) {
    o.outputs_stale = true;
    o.output_alpha = o.stepped ? alpha : 1.f;
  };
  for (int s = 0; s < steps; ++s) {
    const bool last = s + 1 == steps;
    const double t = double(w.stats.internal_steps + 1) * h;
    for (std::size_t k = 0; k < w.order.size(); ++k) {
      // (The slot's pointer unchecked: get() would read the object, the very miss to hide.)
      if (k + 2 < w.order.size())
        if (const Object* later = w.slots[w.order[k + 2].index].get()) detail::prefetch_fields(*later);
      if (k + 1 < w.order.size())
        if (const Object* next = w.get(w.order[k + 1])) detail::prefetch_tables(*next, float(h));
      if (Object* o = w.get(w.order[k])) {
        if (s == 0 && o->driven()) w.take_sample(*o);
        w.step_object(*o, float(h), t, between && last);
        if (last) done(*o);
      }
    }
    ++w.stats.internal_steps;
  }
  if (steps == 0)
    for (const ObjectId id : w.order)
      if (Object* o = w.get(id)) {
        if (o->driven()) w.take_sample(*o);
        done(*o);
      }
}

std::size_t World::stroke_count(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? o->strokes.size() : 0;
}

std::span<const glm::vec2> World::deformed_stroke(ObjectId id, std::size_t k) const {
  const Object* o = impl_->ready(id);
  if (!o || k >= o->strokes.size()) return {};
  return std::span<const glm::vec2>(o->stroke_out).subspan(o->stroke_offset[k], o->stroke_offset[k + 1] - o->stroke_offset[k]);
}

Status World::read_deformed_stroke(ObjectId id, std::size_t k, std::span<glm::vec2> out) const {
  const Object* o = impl_->ready(id);
  if (!o) return not_found("read_deformed_stroke");
  if (k >= o->strokes.size())
    return {StatusCode::kInvalidArgument, "read_deformed_stroke: stroke " + std::to_string(k) + " of " +
                                              std::to_string(o->strokes.size())};
  const auto s = deformed_stroke(id, k);
  if (out.size() != s.size())
    return {StatusCode::kInvalidArgument, "read_deformed_stroke: buffer holds " + std::to_string(out.size()) +
                                              " points, stroke has " + std::to_string(s.size())};
  std::copy(s.begin(), s.end(), out.begin());
  return {};
}

std::span<const Stroke> World::strokes(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? std::span<const Stroke>(o->strokes) : std::span<const Stroke>{};
}
std::span<const glm::vec2> World::sprite_vertices(ObjectId id) const {
  const Object* o = impl_->ready(id);
  return o ? std::span<const glm::vec2>(o->sprite_out) : std::span<const glm::vec2>{};
}
std::span<const glm::vec2> World::sprite_uvs(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? std::span<const glm::vec2>(o->sprite_uv) : std::span<const glm::vec2>{};
}
LatticeView World::lattice(ObjectId id) const {
  const Object* o = impl_->ready(id);
  if (!o) return {};
  return {o->grid, o->out_x, o->out_y, o->rest_x, o->rest_y, o->roles, o->solid};
}
std::span<const Trail> World::trails(ObjectId id) const {
  const Object* o = impl_->ready(id);
  return o ? std::span<const Trail>(o->trails_out.data(), std::size_t(o->trail_count)) : std::span<const Trail>{};
}
std::span<const glm::vec2> World::line_of_action(ObjectId id) const {
  const Object* o = impl_->ready(id);
  return o ? std::span<const glm::vec2>(o->line_out) : std::span<const glm::vec2>{};
}
std::span<const glm::vec2> World::path(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? std::span<const glm::vec2>(o->path_out) : std::span<const glm::vec2>{};
}
ControlPoint World::control_point(ObjectId id) const {
  const Object* o = impl_->get(id);
  if (!o) return {};
  const float u = detail::clamp01(o->amps.slow_in_out.control_point);
  return {u, apply(o->lock, detail::centre_at(o->baked, u))};
}
float World::phase(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? float(o->phase) : 0.f;
}
float World::path_parameter(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? o->u : 0.f;
}
const AmplifierSettings* World::amplifiers(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? &o->amps : nullptr;
}
const SolverSettings* World::solver(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? &o->solver : nullptr;
}
const Motion* World::motion(ObjectId id) const {
  const Object* o = impl_->get(id);
  return o ? &o->motion : nullptr;
}

void World::debug_draw(DebugDraw& draw) const {
  for (const ObjectId id : impl_->order) {
    const Object* o = impl_->ready(id);
    if (!o) continue;
    draw.lattice(id, lattice(id));
    if (!o->path_out.empty()) draw.path(id, o->path_out);
    draw.line_of_action(id, o->line_out);
    for (const Trail& t : trails(id)) draw.trail(id, t);
    if (o->recorded()) draw.control_point(id, control_point(id));
  }
}

const WorldSettings& World::settings() const { return impl_->settings; }
const StepStats& World::stats() const { return impl_->stats; }
double World::time() const { return impl_->clock; }

}  // namespace toonamp
