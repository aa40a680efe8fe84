#version 450
// Coverage of a stroke capsule (see toonamp/render/stroke_renderer.h for the blending scheme).

struct Segment {        // as in stroke.vert
  vec4 corners01;
  vec4 corners23;
  vec4 a_dir;
  vec4 shape;
  float rb;
  uint color;
  float depth;
  uint window;
  uint far_first;
  uint far_count;
  uvec2 padding;
};

layout(std430, set = 0, binding = 0) readonly buffer Segments { Segment segments[]; };
layout(std430, set = 0, binding = 1) readonly buffer FarOverlaps { uint far[]; };

layout(location = 0) flat in vec4 a_dir;
layout(location = 1) flat in vec4 shape;
layout(location = 2) flat in float rb;
layout(location = 3) flat in vec4 color;
layout(location = 4) flat in float depth;
layout(location = 5) flat in uint index;
layout(location = 6) flat in uint window;
layout(location = 7) flat in uvec2 far_range;

layout(push_constant) uniform Tile {
  vec2 origin;
  vec2 to_clip;
} tile;

layout(location = 0) out vec4 out_color;
layout(depth_greater) out float gl_FragDepth;

// Signed distance to an uneven capsule (Inigo Quilez's sdUnevenCapsule, in the segment's frame:
// y along a->b, x across). Mirrors capsule_distance() in stroke_geometry.cpp. `precise` keeps
// the result bit-identical wherever it is evaluated, so neighbours agree on who is nearest.
float capsule_distance(vec2 p, vec4 ad, vec4 sh, float r_b) {
  precise vec2 q = p - ad.xy;
  precise float y = q.x * ad.z + q.y * ad.w;
  precise float x = abs(q.x * ad.w - q.y * ad.z);
  precise float k = sh.z * y - sh.y * x;
  precise float d;
  if (k < 0.0) {
    d = sqrt(q.x * q.x + q.y * q.y) - sh.w;
  } else if (k > sh.z * sh.x) {
    precise float e = y - sh.x;
    d = sqrt(x * x + e * e) - r_b;
  } else {
    d = sh.z * x + sh.y * y - sh.w;
  }
  return d;
}

void main() {
  const vec2 p = gl_FragCoord.xy + tile.origin;
  precise float d = capsule_distance(p, a_dir, shape, rb);
  if (d >= 0.5) discard;
  if (d > -0.5) {
    // Anti-aliased edge: only the nearest of the overlapping segments of this stroke shades
    // it, with the union's coverage. (The 1e-3 px slack lets near-ties both shade rather than
    // neither; depth then keeps one.) Inside (d <= -0.5) coverage is 1 whoever shades it.
    const uint last = index + (window >> 16);
    for (uint j = index - (window & 0xffffu); j <= last; ++j) {
      if (j == index) continue;
      precise float dj = capsule_distance(p, segments[j].a_dir, segments[j].shape, segments[j].rb);
      if (dj + 1e-3 < d) discard;
    }
    for (uint k = far_range.x; k < far_range.x + far_range.y; ++k) {
      const uint j = far[k];
      precise float dj = capsule_distance(p, segments[j].a_dir, segments[j].shape, segments[j].rb);
      if (dj + 1e-3 < d) discard;
    }
  }
  // Box-filter coverage of a 1 px pixel by a straight edge at distance d, in 1/255 steps.
  const float steps = floor(clamp(0.5 - d, 0.0, 1.0) * 255.0 + 0.5);
  if (steps <= 0.0) discard;
  const float a = color.a * (steps / 255.0);
  out_color = vec4(color.rgb * a, a);
  // Less coverage = farther, inside this stroke's level: a later fragment of the same stroke
  // replaces this one only with more coverage; exact (multiples of 2^-22 near 1).
  gl_FragDepth = depth + (255.0 - steps) * (1.0 / 4194304.0);
}
