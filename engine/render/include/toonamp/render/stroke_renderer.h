#pragma once
// Offscreen stroke rendering on the GPU, with readback to an Image.
//
// How a semi-transparent stroke is blended once even where its own segments overlap (joins,
// 180° turns, runs of short wide segments, loops) -- every pixel of a stroke is shaded by
// exactly one of its segments, with the coverage of their union:
//  1. Cut joins: where two consecutive segments meet at up to 120° and are long for their
//     width, both quads are cut along the bisector of the join and share that edge exactly
//     (tessellate_strokes); the rasteriser shades each pixel once, and on each side the
//     distance to that side's capsule is the distance to the union. Most joins of a drawn
//     stroke are such.
//  2. Competitors: any other pair of segments of the stroke whose quads and capsules overlap
//     (sharp turns, short wide segments, the stroke crossing itself) is listed on the CPU;
//     stroke.frag gives a shared pixel to the nearer segment (exact signed distance,
//     computed bit-identically by both, ties to the lower index) and the other writes
//     transparent black, which leaves the pixel as it was.
// No depth test and no discard (both cost more than this on lavapipe). Limit: beyond
// kMaxCompetitors overlapping segments for one segment (a scribble over one spot) the rest
// blend twice. Colours blend premultiplied in sRGB-encoded space (R8G8B8A8_UNORM), as Cairo
// does. All strokes of a frame go in a handful of indexed draws (at most kMaxStrokeDraws, see
// plan_draws): the segments with competitors through a pipeline that compares, the others
// through one that does not, later strokes on top wherever they share pixels.

#include <cstdint>
#include <memory>
#include <span>

#include "toonamp/render/device.h"
#include "toonamp/render/image.h"
#include "toonamp/render/sprite.h"
#include "toonamp/render/stroke_geometry.h"
#include "toonamp/stroke.h"

namespace toonamp::render {

struct MeshScene;  // render/skinned.h

// Largest width or height of a frame.
constexpr std::uint32_t kMaxTargetSize = 16384;
// Largest frame, in bytes of RGBA8 (the Image the CPU holds): 512 MiB, e.g. 16384 x 8192.
// 16384 x 16384 (1 GiB) is refused. The GPU side is tiled, so its memory stays small.
constexpr std::uint64_t kMaxImageBytes = std::uint64_t(512) << 20;

struct Frame {
  std::uint32_t width = 0, height = 0;
  Color background{1.f, 1.f, 1.f, 1.f};
  View view{};
};

struct RendererOptions {
  // Largest GPU target side; bigger frames are drawn in tiles of at most this size (clamped
  // to the device's limits). Small values are for tests of tiling.
  std::uint32_t max_tile_size = 2048;
};

struct FrameStats {
  std::uint32_t segments = 0, triangles = 0, draw_calls = 0, tiles = 0, strokes = 0;
  std::uint32_t sprites = 0, texture_uploads = 0;  // sprites drawn; textures uploaded this frame
  std::uint32_t meshes = 0;                         // skinned meshes drawn
};

class StrokeRenderer {
 public:
  explicit StrokeRenderer(Device& device, RendererOptions options = {});
  ~StrokeRenderer();
  StrokeRenderer(const StrokeRenderer&) = delete;
  StrokeRenderer& operator=(const StrokeRenderer&) = delete;

  // Draws the strokes (array order, later on top) over the background and reads the result
  // back. Throws Error for a size of 0, over kMaxTargetSize, or over kMaxImageBytes, or a
  // Vulkan failure. Cost: tessellation O(points) + one GPU pass per tile + readback.
  Image render(const Frame& frame, std::span<const Stroke> strokes);

  // The same drawing without readback: waits until the GPU has finished. The target is kept
  // and reused while frames keep their size (the benchmark's frame).
  void draw(const Frame& frame, std::span<const Stroke> strokes);

  // The same with sprites (render/sprite.h) under the strokes: sprites first, in array order,
  // then the strokes, in one target. Textures are uploaded once and kept while they are drawn
  // (keyed by the Image's address and pixels). Throws Error as render() does, and for a sprite
  // whose mesh sizes disagree or which has no texture. Cost: render()'s plus the sprites'
  // vertices, and an upload per new texture.
  Image render(const Frame& frame, std::span<const SpriteMesh> sprites, std::span<const Stroke> strokes);
  void draw(const Frame& frame, std::span<const SpriteMesh> sprites, std::span<const Stroke> strokes);

  // The same with skinned meshes (render/skinned.h) between the sprites and the strokes: sprites,
  // then the meshes (depth tested among themselves, seen through meshes.camera, whose pixels are
  // the frame's; the frame's View does not apply to them), then the strokes over everything.
  // Throws Error as above and for a mesh whose sizes or indices disagree.
  Image render(const Frame& frame, std::span<const SpriteMesh> sprites, const MeshScene& meshes,
               std::span<const Stroke> strokes);
  // The same without readback (the editor's clip preview, copied into the window from target()).
  void draw(const Frame& frame, std::span<const SpriteMesh> sprites, const MeshScene& meshes,
            std::span<const Stroke> strokes);

  // The benchmark's ceiling: the very triangles `strokes` tessellate to, drawn through a
  // pass-through vertex shader and a constant-colour fragment shader (no blending, no depth
  // test) into the same target and pass. set_raw_triangles uploads them once; draw_raw_triangles
  // draws them (frame must have the size given to set_raw_triangles) and waits.
  void set_raw_triangles(const Frame& frame, std::span<const Stroke> strokes);
  void draw_raw_triangles();

  const FrameStats& last_stats() const { return stats_; }

  // For the editor's swapchain (render/swapchain.h): the GPU image (a VkImage handle) the last
  // draw() or render() left its last tile in -- R8G8B8A8_UNORM, premultiplied, in layout
  // TRANSFER_SRC_OPTIMAL, finished -- and that tile's size. Valid until the next call that draws.
  struct Target {
    std::uint64_t image = 0;
    std::uint32_t width = 0, height = 0;
  };
  Target target() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  FrameStats stats_;
};

}  // namespace toonamp::render
