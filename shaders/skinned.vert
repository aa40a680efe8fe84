#version 450
// Skinned meshes (see toonamp/render/skinned.h): linear blend skinning with four influences,
// the same arithmetic as toonamp::skin() (skeleton/skinning.cpp): the 3x4 parts of the four
// palette matrices blended by the weights, then applied to the bind position and normal.

layout(location = 0) in vec3 position;  // bind pose
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
layout(location = 3) in uvec4 joints;   // palette indices
layout(location = 4) in vec4 weights;

layout(std430, set = 0, binding = 0) readonly buffer Palette { mat4 palette[]; };

layout(push_constant) uniform Draw {
  mat4 world_to_pixels;  // homogeneous; x, y in frame pixels after the divide, z depth in [0, 1]
  vec4 tile;             // origin.xy (the tile's top-left pixel), to_clip.xy (2 / tile size)
  vec4 base_color;       // straight
  vec4 light;            // xyz: unit direction towards the light
  uvec4 info;            // x: first palette entry of this mesh, y: 1 when textured
} draw;

layout(location = 0) out vec3 out_normal;
layout(location = 1) out vec2 out_uv;

void main() {
  const uint base = draw.info.x;
  const mat4 m0 = palette[base + joints.x], m1 = palette[base + joints.y];
  const mat4 m2 = palette[base + joints.z], m3 = palette[base + joints.w];
  const vec3 c0 = vec3(m0[0]) * weights.x + vec3(m1[0]) * weights.y + vec3(m2[0]) * weights.z + vec3(m3[0]) * weights.w;
  const vec3 c1 = vec3(m0[1]) * weights.x + vec3(m1[1]) * weights.y + vec3(m2[1]) * weights.z + vec3(m3[1]) * weights.w;
  const vec3 c2 = vec3(m0[2]) * weights.x + vec3(m1[2]) * weights.y + vec3(m2[2]) * weights.z + vec3(m3[2]) * weights.w;
  const vec3 c3 = vec3(m0[3]) * weights.x + vec3(m1[3]) * weights.y + vec3(m2[3]) * weights.z + vec3(m3[3]) * weights.w;
  const vec3 world = c0 * position.x + c1 * position.y + c2 * position.z + c3;
  out_normal = c0 * normal.x + c1 * normal.y + c2 * normal.z;
  out_uv = uv;
  const vec4 p = draw.world_to_pixels * vec4(world, 1.0);
  gl_Position = vec4((p.xy - draw.tile.xy * p.w) * draw.tile.zw - p.w, p.z, p.w);
}
