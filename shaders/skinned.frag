#version 450
// Cartoon shading: two tones with a soft step between them (lit / shadow), base colour times
// the base-colour texture, premultiplied out.

layout(set = 1, binding = 0) uniform sampler2D base_texture;

layout(push_constant) uniform Draw {
  mat4 world_to_pixels;
  vec4 tile;
  vec4 base_color;
  vec4 light;
  uvec4 info;
} draw;

layout(location = 0) in vec3 normal;
layout(location = 1) in vec2 uv;
layout(location = 0) out vec4 out_color;

void main() {
  const float len = length(normal);
  vec3 n = len > 0.0 ? normal / len : vec3(0.0, 1.0, 0.0);
  if (!gl_FrontFacing) n = -n;  // two-sided: thin parts (ears, tails) are lit on both sides
  const float lit = smoothstep(-0.1, 0.25, dot(n, draw.light.xyz));
  vec4 c = draw.base_color;
  if (draw.info.y != 0u) {
    const vec4 t = texture(base_texture, uv);  // premultiplied
    c = vec4(c.rgb * t.rgb * c.a, c.a * t.a);  // premultiplied
  } else {
    c.rgb *= c.a;
  }
  if (c.a < 0.02) discard;
  out_color = vec4(c.rgb * mix(0.68, 1.0, lit), c.a);
}
