// The C API's world and objects: each function checks all its arguments first (so a failing call
// changes nothing), converts them to the C++ structs, and calls toonamp::World.
#include <cfloat>
#include <climits>
#include <vector>

#include "c_api.h"
#include "toonamp/memory.h"
#include "toonamp/version.h"

using namespace toonamp;
using namespace toonamp::capi;

void toonamp::capi::AmplifierArrays::release() {
  for (auto* v : {&slow_profile, &squash_profile}) v->clear(), v->shrink_to_fit();
  slow_points.clear(), slow_points.shrink_to_fit();
  pose.clear(), pose.shrink_to_fit();
}

namespace {

bool has_host_memory(const toonamp_world_settings& s) { return s.allocate && s.deallocate; }

WorldSettings world_settings(const toonamp_world_settings& c, std::pmr::memory_resource* memory) {
  WorldSettings s = to_cpp(c);
  s.memory = memory;
  return s;
}

}  // namespace

toonamp_world::toonamp_world(const toonamp_world_settings& settings)
    : c_settings(settings),
      host(settings.allocate, settings.deallocate, settings.memory_user),
      memory(has_host_memory(settings) ? static_cast<std::pmr::memory_resource*>(&host) : huge_page_memory()),
      world(world_settings(settings, memory)),
      arrays(memory) {}

toonamp_world* toonamp_world::make(const toonamp_world_settings& settings) {
  if (!has_host_memory(settings)) return new toonamp_world(settings);
  void* p = settings.allocate(sizeof(toonamp_world), alignof(toonamp_world), settings.memory_user);
  if (!p) throw std::bad_alloc();
  try {
    return new (p) toonamp_world(settings);
  } catch (...) {
    settings.deallocate(p, sizeof(toonamp_world), alignof(toonamp_world), settings.memory_user);
    throw;
  }
}

void toonamp_world::destroy(toonamp_world* world) {
  if (!world) return;
  if (!has_host_memory(world->c_settings)) {
    delete world;
    return;
  }
  const toonamp_world_settings s = world->c_settings;
  world->~toonamp_world();
  s.deallocate(world, sizeof(toonamp_world), alignof(toonamp_world), s.memory_user);
}

namespace {

// The C++ world of a checked handle (the C API's readers are const, as World's are).
World& cpp(toonamp_world* w) { return w->world; }
const World& cpp(const toonamp_world* w) { return w->world; }

// The whole of a setter of one object's settings struct: checks the world, the id and the struct
// (not NULL, then check(c, name, *value)), then returns set()'s status. `function` names the C
// function in messages; nothing escapes.
template <class Struct, class Set>
toonamp_result set_object(const char* function, toonamp_world* world, toonamp_object_id id, const Struct* value,
                          const char* name, void (*check)(Check&, const char*, const Struct&), Set&& set) noexcept {
  return guarded(function, [&] {
    Check c(function);
    if (live(c, world, id) && c.pointer(value, "%s", name)) check(c, name, *value);
    if (!c.ok()) return c.result();
    return from_status(function, set());
  });
}

}  // namespace

extern "C" {

const char* toonamp_version(void) { return toonamp::version(); }

// --- the world ----------------------------------------------------------------------------------

toonamp_result toonamp_world_create(const toonamp_world_settings* settings, toonamp_world** out) {
  static constexpr const char* fn = "toonamp_world_create";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(out, "out");
    const toonamp_world_settings s = settings ? *settings : toonamp_default_world_settings();
    check_world_settings(c, "settings", s);
    if (!c.ok()) return c.result();
    *out = toonamp_world::make(s);
    return TOONAMP_OK;
  });
}

void toonamp_world_destroy(toonamp_world* world) { toonamp_world::destroy(world); }

toonamp_result toonamp_world_get_settings(const toonamp_world* world, toonamp_world_settings* out) {
  return value_out(__func__, world, "world", out, "out", [&] {
    toonamp_world_settings s = to_c(cpp(world).settings());
    s.allocate = world->c_settings.allocate, s.deallocate = world->c_settings.deallocate;
    s.memory_user = world->c_settings.memory_user;
    return s;
  });
}

toonamp_result toonamp_world_step(toonamp_world* world, float dt) {
  static constexpr const char* fn = "toonamp_world_step";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(world, "world");
    c.number(dt, 0.0, FLT_MAX, "dt");
    if (!c.ok()) return c.result();
    cpp(world).step(dt);
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_world_time(const toonamp_world* world, double* out) {
  return value_out(__func__, world, "world", out, "out", [&] { return cpp(world).time(); });
}

toonamp_result toonamp_world_get_stats(const toonamp_world* world, toonamp_step_stats* out) {
  return value_out(__func__, world, "world", out, "out", [&] {
    const StepStats& s = cpp(world).stats();
    return toonamp_step_stats{s.internal_steps, s.dropped_steps, s.guard_events, s.goal_blends,
                              s.lattice_repairs, s.lattice_snaps, s.teleports, s.impacts};
  });
}

// --- objects ------------------------------------------------------------------------------------

toonamp_result toonamp_world_create_object(toonamp_world* world, const toonamp_object_desc* desc,
                                           toonamp_object_id* out) {
  static constexpr const char* fn = "toonamp_world_create_object";
  return guarded(fn, [&] {
    Check c(fn);
    c.pointer(world, "world");
    c.pointer(desc, "desc");
    c.pointer(out, "out");
    if (c.ok()) check_object_desc(c, "desc", *desc);
    if (!c.ok()) return c.result();
    ObjectId id;
    if (Status s = cpp(world).create_object(to_cpp(*desc), id); !s) return from_status(fn, s);
    *out = to_c(id);
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_world_destroy_object(toonamp_world* world, toonamp_object_id id) {
  static constexpr const char* fn = "toonamp_world_destroy_object";
  return guarded(fn, [&] {
    Check c(fn);
    if (!live(c, world, id)) return c.result();
    if (Status s = cpp(world).destroy_object(to_cpp(id)); !s) return from_status(fn, s);
    if (id.index < world->arrays.size()) world->arrays[id.index].release();
    return TOONAMP_OK;
  });
}

bool toonamp_world_is_valid(const toonamp_world* world, toonamp_object_id id) {
  return world && cpp(world).valid(to_cpp(id));
}

toonamp_result toonamp_world_set_motion(toonamp_world* world, toonamp_object_id id, const toonamp_motion* motion) {
  return set_object(__func__, world, id, motion, "motion", check_motion,
                    [&] { return cpp(world).set_motion(to_cpp(id), to_cpp(*motion)); });
}

toonamp_result toonamp_world_set_amplifiers(toonamp_world* world, toonamp_object_id id,
                                            const toonamp_amplifier_settings* settings) {
  return set_object(__func__, world, id, settings, "settings", check_amplifiers,
                    [&] { return cpp(world).set_amplifiers(to_cpp(id), to_cpp(*settings)); });
}

toonamp_result toonamp_world_get_amplifiers(toonamp_world* world, toonamp_object_id id,
                                            toonamp_amplifier_settings* out) {
  static constexpr const char* fn = "toonamp_world_get_amplifiers";
  return guarded(fn, [&] {
    Check c(fn);
    if (live(c, world, id)) c.pointer(out, "out");
    if (!c.ok()) return c.result();
    if (world->arrays.size() <= id.index) world->arrays.resize(std::size_t(id.index) + 1);
    to_c(*cpp(world).amplifiers(to_cpp(id)), world->arrays[id.index], *out);
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_world_set_solver(toonamp_world* world, toonamp_object_id id,
                                        const toonamp_solver_settings* settings) {
  return set_object(__func__, world, id, settings, "settings", check_solver,
                    [&] { return cpp(world).set_solver(to_cpp(id), to_cpp(*settings)); });
}

toonamp_result toonamp_world_get_solver(const toonamp_world* world, toonamp_object_id id,
                                        toonamp_solver_settings* out) {
  static constexpr const char* fn = "toonamp_world_get_solver";
  return guarded(fn, [&] {
    Check c(fn);
    if (live(c, world, id)) c.pointer(out, "out");
    if (!c.ok()) return c.result();
    *out = to_c(*cpp(world).solver(to_cpp(id)));
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_world_paint_roles(toonamp_world* world, toonamp_object_id id, const toonamp_vec2* polygon,
                                         size_t point_count, toonamp_node_role role) {
  static constexpr const char* fn = "toonamp_world_paint_roles";
  return guarded(fn, [&] {
    Check c(fn);
    if (live(c, world, id) && c.array(polygon, point_count, "polygon")) {
      c.integer(static_cast<long long>(point_count), 3, LLONG_MAX, "point_count");
      for (std::size_t i = 0; i < point_count && c.ok(); ++i) c.position(polygon[i], "polygon[%zu]", i);
      c.integer(role, TOONAMP_NODE_PASSIVE, TOONAMP_NODE_STATIONARY, "role");
    }
    if (!c.ok()) return c.result();
    std::vector<glm::vec2> points(point_count);
    for (std::size_t i = 0; i < point_count; ++i) points[i] = to_cpp(polygon[i]);
    return from_status(fn, cpp(world).paint_roles(to_cpp(id), points, NodeRole(role)));
  });
}

toonamp_result toonamp_world_set_roles(toonamp_world* world, toonamp_object_id id, const uint8_t* roles,
                                       size_t count) {
  static constexpr const char* fn = "toonamp_world_set_roles";
  return guarded(fn, [&] {
    Check c(fn);
    if (live(c, world, id) && c.array(roles, count, "roles")) {
      const std::size_t nodes = std::size_t(cpp(world).lattice(to_cpp(id)).grid.node_count());
      c.that(count == nodes, TOONAMP_ERROR_INVALID_ARGUMENT, "count = %zu but the lattice has %zu nodes", count, nodes);
      for (std::size_t i = 0; i < count && c.ok(); ++i)
        c.integer(roles[i], TOONAMP_NODE_PASSIVE, TOONAMP_NODE_STATIONARY, "roles[%zu]", i);
    }
    if (!c.ok()) return c.result();
    std::vector<NodeRole> painted(count);
    for (std::size_t i = 0; i < count; ++i) painted[i] = NodeRole(roles[i]);
    return from_status(fn, cpp(world).set_roles(to_cpp(id), painted));
  });
}

toonamp_result toonamp_world_set_transform(toonamp_world* world, toonamp_object_id id, toonamp_rigid2 transform) {
  static constexpr const char* fn = "toonamp_world_set_transform";
  return guarded(fn, [&] {
    Check c(fn);
    if (live(c, world, id)) check_transform(c, "transform", transform);
    if (!c.ok()) return c.result();
    return from_status(fn, cpp(world).set_transform(to_cpp(id), to_cpp(transform)));
  });
}

toonamp_result toonamp_world_teleport(toonamp_world* world, toonamp_object_id id, toonamp_rigid2 transform) {
  static constexpr const char* fn = "toonamp_world_teleport";
  return guarded(fn, [&] {
    Check c(fn);
    if (live(c, world, id)) check_transform(c, "transform", transform);
    if (!c.ok()) return c.result();
    return from_status(fn, cpp(world).teleport(to_cpp(id), to_cpp(transform)));
  });
}

toonamp_result toonamp_world_reset(toonamp_world* world, toonamp_object_id id) {
  static constexpr const char* fn = "toonamp_world_reset";
  return guarded(fn, [&] {
    Check c(fn);
    live(c, world, id);
    if (!c.ok()) return c.result();
    return from_status(fn, cpp(world).reset(to_cpp(id)));
  });
}

toonamp_result toonamp_world_impact(toonamp_world* world, toonamp_object_id id, toonamp_vec2 normal, float speed) {
  static constexpr const char* fn = "toonamp_world_impact";
  return guarded(fn, [&] {
    Check c(fn);
    if (live(c, world, id)) {
      c.position(normal, "normal");
      c.number(speed, 0.0, 1e7, "speed");
    }
    if (!c.ok()) return c.result();
    return from_status(fn, cpp(world).impact(to_cpp(id), to_cpp(normal), speed));
  });
}

toonamp_result toonamp_world_anticipate(toonamp_world* world, toonamp_object_id id, toonamp_vec2 direction,
                                        float duration, float turn) {
  static constexpr const char* fn = "toonamp_world_anticipate";
  return guarded(fn, [&] {
    Check c(fn);
    if (live(c, world, id)) {
      c.position(direction, "direction");
      c.number(duration, double(1.f / 120.f), 10.0, "duration");
      c.number(turn, -1.0, 1.0, "turn");
    }
    if (!c.ok()) return c.result();
    return from_status(fn, cpp(world).anticipate(to_cpp(id), to_cpp(direction), duration, turn));
  });
}

toonamp_result toonamp_world_set_parent(toonamp_world* world, toonamp_object_id child, toonamp_object_id parent) {
  static constexpr const char* fn = "toonamp_world_set_parent";
  return guarded(fn, [&] {
    Check c(fn);
    if (live(c, world, child, "child")) live(c, world, parent, "parent");
    if (!c.ok()) return c.result();
    return from_status(fn, cpp(world).set_parent(to_cpp(child), to_cpp(parent)));
  });
}

toonamp_result toonamp_world_clear_parent(toonamp_world* world, toonamp_object_id child) {
  static constexpr const char* fn = "toonamp_world_clear_parent";
  return guarded(fn, [&] {
    Check c(fn);
    if (!live(c, world, child, "child")) return c.result();
    return from_status(fn, cpp(world).clear_parent(to_cpp(child)));
  });
}

}  // extern "C"
