#version 450
// The texture is premultiplied on upload, so linear filtering does not bleed the colour of
// transparent texels into the edges, and the result blends premultiplied "over".

layout(set = 0, binding = 0) uniform sampler2D sprite;

layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 out_color;

void main() { out_color = texture(sprite, uv); }
