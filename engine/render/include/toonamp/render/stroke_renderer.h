#pragma once
// Offscreen stroke rendering on the GPU, with readback to an Image.
//
// How a semi-transparent stroke is blended once even where its own segments overlap (joins,
// 180° turns, runs of short wide segments, loops): every segment is a quad whose fragment
// shader computes the exact signed distance to its capsule and, in the 1 px anti-aliasing
// band, to the capsules of the other segments of the stroke that overlap it (found on the
// CPU: StrokeSegment::before/after for neighbours, far_overlaps for parts that come back).
//  1. Ownership: an edge pixel is shaded only by the nearest of those segments (near-ties
//     may both shade), with the union's coverage (the least distance): no seam at a join or
//     crossing, no double blend on an edge.
//  2. Depth: each stroke has its own depth level (later strokes nearer) and a fragment writes
//     level + (1 - coverage) * step, with the test LESS. So a stroke's interior (coverage 1)
//     is blended at most once however many of its segments cover it, near-ties on an edge
//     keep one, and in the rare case the overlap lists are full (over kMaxFarOverlaps: a
//     scribble over one spot) a lower coverage is replaced by a higher one -- exact for an
//     opaque stroke, at worst a slightly darker 1 px edge for a translucent one.
// Colours blend premultiplied in sRGB-encoded space (R8G8B8A8_UNORM), as Cairo does.
// All strokes of a frame go in one indexed draw (one per kStrokesPerDepthEpoch strokes).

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
