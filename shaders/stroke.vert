#version 450
// Stroke capsule quads (see toonamp/render/stroke_renderer.h). Vertex pulling: vertex 4*i+k
// is corner k of segment i.

struct Segment {        // toonamp::render::StrokeSegment, 96 bytes
  vec4 corners01;       // corner 0 xy, corner 1 xy (pixels)
  vec4 corners23;
  vec4 a_dir;           // a.xy, dir.xy
  vec4 shape;           // length, sin_taper, cos_taper, ra
  float rb;
  uint color;           // straight RGBA8, red in the low byte
  float depth;
  uint window;          // neighbours to compare with: before (low 16 bits), after (high 16)
  uint far_first;       // further overlapping segments: far[far_first .. far_first + far_count)
  uint far_count;
  uvec2 padding;
};

layout(std430, set = 0, binding = 0) readonly buffer Segments { Segment segments[]; };

layout(push_constant) uniform Tile {
  vec2 origin;          // the tile's top-left pixel in the frame
  vec2 to_clip;         // 2 / tile size
} tile;

layout(location = 0) flat out vec4 a_dir;
layout(location = 1) flat out vec4 shape;
layout(location = 2) flat out float rb;
layout(location = 3) flat out vec4 color;     // straight rgb, alpha
layout(location = 4) flat out float depth;
layout(location = 5) flat out uint index;
layout(location = 6) flat out uint window;
layout(location = 7) flat out uvec2 far_range;  // first, count

void main() {
  index = uint(gl_VertexIndex) >> 2;
  const uint corner = uint(gl_VertexIndex) & 3u;
  const vec4 c = (corner & 2u) == 0u ? segments[index].corners01 : segments[index].corners23;
  const vec2 p = (corner & 1u) == 0u ? c.xy : c.zw;
  depth = segments[index].depth;
  gl_Position = vec4((p - tile.origin) * tile.to_clip - 1.0, depth, 1.0);
  a_dir = segments[index].a_dir;
  shape = segments[index].shape;
  rb = segments[index].rb;
  color = unpackUnorm4x8(segments[index].color);
  window = segments[index].window;
  far_range = uvec2(segments[index].far_first, segments[index].far_count);
}
