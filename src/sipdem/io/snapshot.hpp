#pragma once
// Pictures with cairo: a snapshot of the hopper (walls and every particle's true
// outline, filled by initial height layer or by speed, with a caption), and heat maps of
// cell fields. PNGs are written atomically (encoded in memory, then renamed into place).
#include <string>
#include <vector>

#include "sipdem/geometry/vec2.hpp"
#include "sipdem/measure/fields.hpp"
#include "sipdem/scenario/hopper_case.hpp"

namespace sipdem {

struct Segment {
  Vec2 a, b;
};

struct SnapshotScene {
  Vec2 view_lo, view_hi;             // the part of the plane shown, m
  std::vector<Segment> walls;
  std::vector<Vec2> vertices;        // outlines of all particles, one after another
  std::vector<int64_t> ends;         // end of each particle's outline in `vertices`
  std::vector<int32_t> layer;        // per particle, 0..9
  std::vector<int32_t> species;      // per particle, a mixture's species (empty: all of one)
  std::vector<double> speed;         // per particle, m/s
  double speed_scale = 1.0;          // speed shown as the top of the colour scale, m/s
  std::string caption;
};

// Image width in pixels; the height follows from the view's aspect (rounded to even, as
// H.264 in yuv420p needs even sizes).
inline constexpr int snapshot_width_px = 800;

// The scene as the bytes of a PNG of snapshot_width_px x (even height), and written to
// path. Throw OutputError.
std::string snapshot_png(const SnapshotScene& scene, Colouring colour);
void render_snapshot_png(const std::string& path, const SnapshotScene& scene, Colouring colour);

// One particle as the model sees it (sipdem shape --png): its outline filled, the discs
// of its cover over it with their centres, the centroid marked, and a caption. Throws
// OutputError.
void render_shape_png(const std::string& path, const std::vector<Vec2>& outline, const Decoration& cover,
                      const std::string& caption);

// A heat map of one cell field on `grid` (value lo -> dark, hi -> bright) over the view
// [view_lo, view_hi] (as a snapshot's), with the walls drawn over it and a title with the
// colour range. Throws OutputError.
void render_heatmap_png(const std::string& path, const Grid& grid, const std::vector<double>& values,
                        const std::vector<Segment>& walls, Vec2 view_lo, Vec2 view_hi, double lo, double hi,
                        const std::string& title);

}  // namespace sipdem
