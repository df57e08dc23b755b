#pragma once
// Convex pieces of a simple polygon (Hertel & Mehlhorn 1983): an ear-clipping triangulation
// whose diagonals are then removed wherever the two pieces they part form a strictly convex
// polygon. A piece's vertices are outline vertices, so each of its sides is wholly a side of
// the outline or wholly a diagonal (an internal edge), and no piece has a straight angle.
#include <cstdint>
#include <vector>

#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

struct ConvexPieces {
  std::vector<int32_t> begin;   // pieces + 1: piece p is vertex[begin[p]] .. vertex[begin[p + 1] - 1]
  std::vector<int32_t> vertex;  // outline vertex indices, counter-clockwise within each piece

  size_t count() const { return begin.empty() ? 0 : begin.size() - 1; }
};

// The pieces of a counter-clockwise simple polygon (outline_fault finds none); a strictly
// convex one is one piece. Straight angles of the outline stay vertices of a piece only
// where they are needed, as a triangle's corner that no merge could remove.
ConvexPieces convex_pieces(const std::vector<Vec2>& ccw);

// Whether the piece side from outline vertex a to the next one of the piece, b, is a side
// of the outline (else a diagonal).
constexpr bool is_outline_side(int32_t a, int32_t b, int32_t n) { return b == (a + 1 == n ? 0 : a + 1); }

}  // namespace sipdem
