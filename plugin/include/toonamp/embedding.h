#pragma once
// Embedding: every stroke point / sprite vertex remembers its lattice cell and bilinear weights
// (docs/ARCHITECTURE.md); the deformed position is the weighted sum of the cell's four nodes.

#include <cstdint>
#include <memory_resource>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "toonamp/export.h"
#include "toonamp/lattice.h"

namespace toonamp TOONAMP_VISIBLE {

// Embedded points in structure-of-arrays form: cell index (i + j·(nx−1)) and the local
// coordinates (fx, fy) ∈ [0,1]² inside it. Points outside the lattice are clamped onto it. The
// arrays come from `memory` (a world keeps its objects' embeddings in its own memory).
struct Embedding {
  Embedding() = default;
  explicit Embedding(std::pmr::memory_resource* memory) : cell(memory), fx(memory), fy(memory) {}
  std::pmr::vector<std::uint32_t> cell;
  std::pmr::vector<float> fx, fy;
  std::size_t size() const { return cell.size(); }
};

// Embeds `points` (canvas pixels, rest pose) into `grid`, replacing `out`. Non-finite points are
// placed at the grid's centre. Allocates out's arrays; O(points).
void embed_points(const LatticeGrid& grid, std::span<const glm::vec2> points, Embedding& out);

// Per-cell bilinear coefficients of a deformed lattice: position = a + b·fx + c·fy + d·fx·fy,
// stored as 8 floats per cell (ax, ay, bx, by, cx, cy, dx, dy) so one point reads one 32-byte
// record. `coeffs` holds 8·cell_count floats. O(cells), no allocation.
void bilinear_coefficients(const LatticeGrid& grid, std::span<const float> x,
                           std::span<const float> y, std::span<float> coeffs);

// The cells `embedding` uses, sorted, each once, in an array from `memory`. Allocates (from
// `memory` only); O(points · log points).
std::pmr::vector<std::uint32_t> used_cells(const Embedding& embedding,
                                           std::pmr::memory_resource* memory = std::pmr::get_default_resource());

// As above for the listed cells only (from used_cells); the rest of `coeffs` is left as it was.
// O(listed cells), no allocation.
void bilinear_coefficients(const LatticeGrid& grid, std::span<const float> x, std::span<const float> y,
                           std::span<const std::uint32_t> cells, std::span<float> coeffs);

// Deformed positions of embedded points from coefficients made by bilinear_coefficients.
// `out` holds embedding.size() points. O(points), no allocation.
void deform_points(const Embedding& embedding, std::span<const float> coeffs,
                   std::span<glm::vec2> out);

}  // namespace toonamp
