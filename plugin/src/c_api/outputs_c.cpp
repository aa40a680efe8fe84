// The C API's readers: every output copied into an array the caller owns, with its size written
// back, and a clear failure when the array is too small. No allocation.
#include <span>

#include "c_api.h"

using namespace toonamp;
using namespace toonamp::capi;

namespace {

// The checked world's C++ side (a reader brings the object's outputs up to date: World's readers
// are const and so are these).
const World& cpp(const toonamp_world* w) { return w->world; }

// The whole of a reader of one object: checks the world and the id, then returns body(c), which
// checks the rest and reads. `function` names the C function in messages; nothing escapes.
template <class Body>
toonamp_result read_object(const char* function, const toonamp_world* world, toonamp_object_id id, Body&& body) noexcept {
  return guarded(function, [&] {
    Check c(function);
    if (!live(c, world, id)) return c.result();
    return body(c);
  });
}

// A size written to *count (which must not be NULL).
toonamp_result size_out(Check& c, std::size_t* count, std::size_t size) {
  if (!c.pointer(count, "count")) return c.result();
  *count = size;
  return TOONAMP_OK;
}

bool stroke_in_range(Check& c, const toonamp_world* world, toonamp_object_id id, std::size_t stroke) {
  const std::size_t strokes = cpp(world).stroke_count(to_cpp(id));
  return c.that(stroke < strokes, TOONAMP_ERROR_INVALID_ARGUMENT, "stroke = %zu but the object has %zu strokes",
                stroke, strokes);
}

bool trail_in_range(Check& c, const toonamp_world* world, toonamp_object_id id, std::size_t trail) {
  const std::size_t trails = cpp(world).trails(to_cpp(id)).size();
  return c.that(trail < trails, TOONAMP_ERROR_INVALID_ARGUMENT, "trail = %zu but the object shows %zu trails now",
                trail, trails);
}

// Points (a stroke's, the sprite mesh's, the line of action's) as C vectors.
toonamp_result copy_points(Check& c, const char* name, std::span<const glm::vec2> p, toonamp_vec2* out,
                           std::size_t capacity, std::size_t* count) {
  return copy_out(c, name, out, capacity, count, p.size(), [&](std::size_t i) { return to_c(p[i]); });
}

// Node positions from a lattice view's two coordinate arrays.
toonamp_result copy_nodes(Check& c, const char* name, std::span<const float> x, std::span<const float> y,
                          toonamp_vec2* out, std::size_t capacity, std::size_t* count) {
  return copy_out(c, name, out, capacity, count, x.size(), [&](std::size_t i) { return toonamp_vec2{x[i], y[i]}; });
}

}  // namespace

extern "C" {

// --- strokes ------------------------------------------------------------------------------------

toonamp_result toonamp_world_stroke_count(const toonamp_world* world, toonamp_object_id id, size_t* count) {
  return read_object(__func__, world, id,
                     [&](Check& c) { return size_out(c, count, cpp(world).stroke_count(to_cpp(id))); });
}

toonamp_result toonamp_world_stroke_point_count(const toonamp_world* world, toonamp_object_id id, size_t stroke,
                                                size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    if (!stroke_in_range(c, world, id, stroke)) return c.result();
    return size_out(c, count, cpp(world).strokes(to_cpp(id))[stroke].points.size());
  });
}

toonamp_result toonamp_world_read_stroke(const toonamp_world* world, toonamp_object_id id, size_t stroke,
                                         toonamp_vec2* positions, size_t capacity, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    if (!stroke_in_range(c, world, id, stroke)) return c.result();
    return copy_points(c, "positions", cpp(world).deformed_stroke(to_cpp(id), stroke), positions, capacity, count);
  });
}

toonamp_result toonamp_world_read_stroke_widths(const toonamp_world* world, toonamp_object_id id, size_t stroke,
                                                float* widths, size_t capacity, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    if (!stroke_in_range(c, world, id, stroke)) return c.result();
    const Stroke& s = cpp(world).strokes(to_cpp(id))[stroke];
    return copy_out(c, "widths", widths, capacity, count, s.points.size(),
                    [&](std::size_t i) { return s.points[i].width; });
  });
}

toonamp_result toonamp_world_get_stroke_color(const toonamp_world* world, toonamp_object_id id, size_t stroke,
                                              toonamp_color* out) {
  return read_object(__func__, world, id, [&](Check& c) {
    if (!stroke_in_range(c, world, id, stroke) || !c.pointer(out, "out")) return c.result();
    const Color& k = cpp(world).strokes(to_cpp(id))[stroke].color;
    *out = {k.r, k.g, k.b, k.a};
    return TOONAMP_OK;
  });
}

// --- the sprite ---------------------------------------------------------------------------------

toonamp_result toonamp_world_sprite_mesh_size(const toonamp_world* world, toonamp_object_id id, int32_t* columns,
                                              int32_t* rows) {
  return read_object(__func__, world, id, [&](Check& c) {
    c.pointer(columns, "columns"), c.pointer(rows, "rows");
    if (!c.ok()) return c.result();
    // The mesh's first row is the vertices with v = 0 exactly (v = j / rows).
    const std::span<const glm::vec2> uv = cpp(world).sprite_uvs(to_cpp(id));
    std::size_t first_row = 0;
    while (first_row < uv.size() && uv[first_row].y == 0.f) ++first_row;
    *columns = first_row ? int32_t(first_row - 1) : 0;
    *rows = first_row ? int32_t(uv.size() / first_row - 1) : 0;
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_world_sprite_vertex_count(const toonamp_world* world, toonamp_object_id id, size_t* count) {
  return read_object(__func__, world, id,
                     [&](Check& c) { return size_out(c, count, cpp(world).sprite_uvs(to_cpp(id)).size()); });
}

toonamp_result toonamp_world_read_sprite_vertices(const toonamp_world* world, toonamp_object_id id,
                                                  toonamp_vec2* vertices, size_t capacity, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    return copy_points(c, "vertices", cpp(world).sprite_vertices(to_cpp(id)), vertices, capacity, count);
  });
}

toonamp_result toonamp_world_read_sprite_uvs(const toonamp_world* world, toonamp_object_id id, toonamp_vec2* uvs,
                                             size_t capacity, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    return copy_points(c, "uvs", cpp(world).sprite_uvs(to_cpp(id)), uvs, capacity, count);
  });
}

// --- trails -------------------------------------------------------------------------------------

toonamp_result toonamp_world_trail_count(const toonamp_world* world, toonamp_object_id id, size_t* count) {
  return read_object(__func__, world, id,
                     [&](Check& c) { return size_out(c, count, cpp(world).trails(to_cpp(id)).size()); });
}

toonamp_result toonamp_world_trail_point_count(const toonamp_world* world, toonamp_object_id id, size_t trail,
                                               size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    if (!trail_in_range(c, world, id, trail)) return c.result();
    return size_out(c, count, cpp(world).trails(to_cpp(id))[trail].points.size());
  });
}

toonamp_result toonamp_world_read_trail(const toonamp_world* world, toonamp_object_id id, size_t trail,
                                        toonamp_vec2* points, size_t capacity, size_t* count, float* width) {
  return read_object(__func__, world, id, [&](Check& c) {
    if (!trail_in_range(c, world, id, trail)) return c.result();
    const Trail& t = cpp(world).trails(to_cpp(id))[trail];
    const toonamp_result r = copy_points(c, "points", t.points, points, capacity, count);
    if (r == TOONAMP_OK && width) *width = t.width;
    return r;
  });
}

// --- the lattice and the line of action ----------------------------------------------------------

toonamp_result toonamp_world_get_lattice(const toonamp_world* world, toonamp_object_id id, toonamp_lattice_grid* out) {
  return read_object(__func__, world, id, [&](Check& c) {
    if (!c.pointer(out, "out")) return c.result();
    const LatticeGrid g = cpp(world).lattice(to_cpp(id)).grid;
    *out = {g.nx, g.ny, g.cell_size, to_c(g.origin)};
    return TOONAMP_OK;
  });
}

toonamp_result toonamp_world_lattice_node_count(const toonamp_world* world, toonamp_object_id id, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    return size_out(c, count, std::size_t(cpp(world).lattice(to_cpp(id)).grid.node_count()));
  });
}

toonamp_result toonamp_world_lattice_cell_count(const toonamp_world* world, toonamp_object_id id, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    return size_out(c, count, std::size_t(cpp(world).lattice(to_cpp(id)).grid.cell_count()));
  });
}

toonamp_result toonamp_world_read_lattice_positions(const toonamp_world* world, toonamp_object_id id,
                                                    toonamp_vec2* positions, size_t capacity, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    const LatticeView v = cpp(world).lattice(to_cpp(id));
    return copy_nodes(c, "positions", v.x, v.y, positions, capacity, count);
  });
}

toonamp_result toonamp_world_read_lattice_rest_positions(const toonamp_world* world, toonamp_object_id id,
                                                         toonamp_vec2* positions, size_t capacity, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    const LatticeView v = cpp(world).lattice(to_cpp(id));
    return copy_nodes(c, "positions", v.rest_x, v.rest_y, positions, capacity, count);
  });
}

toonamp_result toonamp_world_read_lattice_roles(const toonamp_world* world, toonamp_object_id id, uint8_t* roles,
                                                size_t capacity, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    const LatticeView v = cpp(world).lattice(to_cpp(id));
    return copy_out(c, "roles", roles, capacity, count, v.roles.size(),
                    [&](std::size_t i) { return uint8_t(v.roles[i]); });
  });
}

toonamp_result toonamp_world_read_lattice_solid(const toonamp_world* world, toonamp_object_id id, uint8_t* solid,
                                                size_t capacity, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    const LatticeView v = cpp(world).lattice(to_cpp(id));
    return copy_out(c, "solid", solid, capacity, count, v.solid.size(), [&](std::size_t i) { return v.solid[i]; });
  });
}

toonamp_result toonamp_world_line_of_action_count(const toonamp_world* world, toonamp_object_id id, size_t* count) {
  return read_object(__func__, world, id,
                     [&](Check& c) { return size_out(c, count, cpp(world).line_of_action(to_cpp(id)).size()); });
}

toonamp_result toonamp_world_read_line_of_action(const toonamp_world* world, toonamp_object_id id,
                                                 toonamp_vec2* points, size_t capacity, size_t* count) {
  return read_object(__func__, world, id, [&](Check& c) {
    return copy_points(c, "points", cpp(world).line_of_action(to_cpp(id)), points, capacity, count);
  });
}

}  // extern "C"
