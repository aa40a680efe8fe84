#version 450
// Stroke capsule quads (see toonamp/render/stroke_renderer.h). Vertex pulling: vertex 4*i+k
// is corner k of segment i. The pixel's position in the capsule's frame is interpolated (an
// affine function of the pixel), so the fragment shader starts from it. Few inputs: on
// lavapipe each costs set-up per triangle.

struct Segment {        // toonamp::render::StrokeSegment, 96 bytes
  vec2 corners[4];      // pixels; indexed by the corner, so one vec2 is read, not two vec4
  vec4 a_dir;           // a.xy, dir.xy
  vec4 shape;           // length, sin_taper, cos_taper, ra
  float rb;
  uint color;           // straight RGBA8, red in the low byte
  uint stroke;
  uint window;          // before (low 16 bits), after (high 16): see StrokeSegment
  uint competitors_first;  // competitors[first .. first + count): segments to compare with
  uint competitors_count;
  uint joins;           // 1/2: cut join with the previous/next segment, 4: has competitors
  uint padding;
};

layout(std430, set = 0, binding = 0) readonly buffer Segments { Segment segments[]; };

layout(push_constant) uniform Tile {
  vec2 origin;          // the tile's top-left pixel in the frame
  vec2 to_clip;         // 2 / tile size
} tile;

// (across, along) in the capsule's frame, then length and ra, the same at every corner (so
// interpolated exactly on llvmpipe, within rounding elsewhere): two input slots in all.
layout(location = 0) noperspective out vec4 local;
layout(location = 1) flat out uvec4 packed;  // straight RGBA8 colour, sin_taper's and rb's bits, index

vec2 to_local(vec2 p, vec4 ad) {
  const vec2 q = p - ad.xy;
  return vec2(q.x * ad.w - q.y * ad.z, q.x * ad.z + q.y * ad.w);
}

void main() {
  const uint index = uint(gl_VertexIndex) >> 2;
  const uint corner = uint(gl_VertexIndex) & 3u;
  const vec2 p = segments[index].corners[corner];
  gl_Position = vec4((p - tile.origin) * tile.to_clip - 1.0, 0.0, 1.0);
  const vec4 shape = segments[index].shape;
  local = vec4(to_local(p, segments[index].a_dir), shape.x, shape.w);
  packed = uvec4(segments[index].color, floatBitsToUint(shape.y), floatBitsToUint(segments[index].rb), index);
}
