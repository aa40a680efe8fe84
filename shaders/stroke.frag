#version 450
// Coverage of a stroke capsule (see toonamp/render/stroke_renderer.h for the blending scheme).
// Two pipelines use it: kCompares false for the segments that have no competitor (nearly all),
// true for the few that do. llvmpipe runs a loop's body at least once under a mask even when
// no lane enters it, so the comparison is compiled out where it is not needed, not skipped.

layout(constant_id = 0) const bool kCompares = true;

struct Segment {        // as in stroke.vert
  vec2 corners[4];
  vec4 a_dir;
  vec4 shape;
  float rb;
  uint color;
  uint stroke;
  uint window;
  uint competitors_first;
  uint competitors_count;
  uint joins;
  uint padding;
};

layout(std430, set = 0, binding = 0) readonly buffer Segments { Segment segments[]; };
layout(std430, set = 0, binding = 1) readonly buffer Competitors { uint competitor[]; };

layout(push_constant) uniform Tile {
  vec2 origin;
  vec2 to_clip;
} tile;

layout(location = 0) noperspective in vec4 local;  // across, along, length, ra
layout(location = 1) flat in uvec4 packed;          // colour, sin_taper's and rb's bits, index

layout(location = 0) out vec4 out_color;

// Signed distance to an uneven capsule (Inigo Quilez's sdUnevenCapsule) from a point given in
// the capsule's frame (x across, y along a->b). Mirrors capsule_distance() in
// stroke_geometry.cpp; written with selects and one square root, which suits SIMD lanes.
float capsule(vec2 l, vec4 sh, float r_b) {
  const float x = abs(l.x), y = l.y;
  const float k = sh.z * y - sh.y * x;
  const bool past_b = k > sh.z * sh.x;
  const float cap = length(vec2(x, past_b ? y - sh.x : y)) - (past_b ? r_b : sh.w);
  return (k < 0.0 || past_b) ? cap : sh.z * x + sh.y * y - sh.w;
}

// The distance used to decide who shades a contested pixel: from the pixel centre and the
// stored capsule, `precise`, so every segment computes bit-identical values for the same pair.
float capsule_exact(vec2 p, uint j) {
  const vec4 ad = segments[j].a_dir;
  precise vec2 q = p - ad.xy;
  precise vec2 l = vec2(q.x * ad.w - q.y * ad.z, q.x * ad.z + q.y * ad.w);
  precise float d = capsule(l, segments[j].shape, segments[j].rb);
  return d;
}

void main() {
  const float sin_taper = uintBitsToFloat(packed.y);
  const vec4 shape = vec4(local.z, sin_taper, sqrt(max(0.0, 1.0 - sin_taper * sin_taper)), local.w);
  float d = capsule(local.xy, shape, uintBitsToFloat(packed.z));
  // A pixel this segment's quad shares with a competitor (another segment of the stroke whose
  // quad and capsule overlap this one's) goes to the nearer one, ties to the lower index:
  // exactly one segment shades it, with the union's coverage. No discard and no depth test:
  // a loser writes transparent black, which "over" leaves unchanged; on lavapipe both
  // discard and depth cost more than this. Most segments have no competitor (cut joins).
  const uint index = packed.w;
  const uint count = kCompares ? segments[index].competitors_count : 0u;
  if (count > 0u) {
    const uint first = segments[index].competitors_first;
    const vec2 p = gl_FragCoord.xy + tile.origin;
    for (uint k = 0u; k < count; ++k) {
      const uint j = competitor[first + k];
      precise float own = capsule_exact(p, index);
      precise float other = capsule_exact(p, j);
      if (other < own || (other == own && j < index)) d = 1.0;
    }
  }
  // Box-filter coverage of a 1 px pixel by a straight edge at distance d.
  const vec4 c = unpackUnorm4x8(packed.x);
  const float a = c.a * clamp(0.5 - d, 0.0, 1.0);
  out_color = vec4(c.rgb * a, a);
}
