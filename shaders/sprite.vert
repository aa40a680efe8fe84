#version 450
// Sprite meshes (see toonamp/render/sprite.h): vertices in frame pixels, texture coordinates.

layout(location = 0) in vec2 position;  // pixels
layout(location = 1) in vec2 uv;

layout(push_constant) uniform Tile {
  vec2 origin;   // the tile's top-left pixel in the frame
  vec2 to_clip;  // 2 / tile size
} tile;

layout(location = 0) out vec2 out_uv;

void main() {
  gl_Position = vec4((position - tile.origin) * tile.to_clip - 1.0, 0.5, 1.0);
  out_uv = uv;
}
