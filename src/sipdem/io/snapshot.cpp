#include "sipdem/io/snapshot.hpp"

#include <cairo.h>
#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdint>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "sipdem/io/output_files.hpp"

namespace sipdem {

namespace {

struct Rgb {
  double r, g, b;
};

// Ten initial height layers in bands of two alternating families (warm / cool), so
// neighbouring layers always contrast, as in the paper's discharge-process figures.
constexpr std::array<Rgb, 10> layer_colours = {{{0.80, 0.25, 0.20}, {0.20, 0.45, 0.75}, {0.95, 0.65, 0.15},
                                               {0.25, 0.65, 0.45}, {0.85, 0.45, 0.55}, {0.35, 0.35, 0.70},
                                               {0.90, 0.80, 0.30}, {0.30, 0.60, 0.70}, {0.75, 0.40, 0.15},
                                               {0.55, 0.70, 0.30}}};

// A perceptually ordered dark-to-bright scale (viridis control points), s in [0, 1].
Rgb scale_colour(double s) {
  constexpr std::array<Rgb, 5> stops = {
      {{0.267, 0.005, 0.329}, {0.230, 0.322, 0.546}, {0.128, 0.567, 0.551}, {0.369, 0.789, 0.383}, {0.993, 0.906, 0.144}}};
  s = std::clamp(std::isfinite(s) ? s : 0.0, 0.0, 1.0) * (stops.size() - 1);
  const size_t k = std::min(static_cast<size_t>(s), stops.size() - 2);
  const double f = s - static_cast<double>(k);
  const Rgb a = stops[k], b = stops[k + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

// Plane -> pixel map: x right, y up in the plane; the caption band sits above the view.
struct View {
  Vec2 lo;
  double scale, margin, top;  // px/m, px, caption band px
  double height;              // image px
  Vec2 px(Vec2 p) const { return {margin + (p.x - lo.x) * scale, height - margin - (p.y - lo.y) * scale}; }
};

constexpr double margin_px = 10.0, caption_px = 28.0;

View make_view(Vec2 lo, Vec2 hi, int& width, int& height) {
  width = snapshot_width_px;
  const double scale = (width - 2.0 * margin_px) / (hi.x - lo.x);
  height = 2 * static_cast<int>(std::ceil(0.5 * ((hi.y - lo.y) * scale + 2.0 * margin_px + caption_px)));
  return {lo, scale, margin_px, caption_px, static_cast<double>(height)};
}

void append_png(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}

// The RGB24 surface as a PNG, by libpng at zlib level 1 with the Sub filter: Cairo's own
// writer (default level, adaptive filters) compresses a little harder at a far higher
// cost per frame.
bool encode_png(cairo_surface_t* surface, std::string& out) {
  const int w = cairo_image_surface_get_width(surface), h = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  std::vector<png_byte> row(static_cast<size_t>(3 * w));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {  // libpng's errors land here; nothing above needs unwinding
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &out, append_png, nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) {
    // CAIRO_FORMAT_RGB24: one native-endian 32-bit word per pixel, 0x00RRGGBB.
    const auto* px = reinterpret_cast<const uint32_t*>(data + static_cast<ptrdiff_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      row[static_cast<size_t>(3 * x)] = static_cast<png_byte>(px[x] >> 16);
      row[static_cast<size_t>(3 * x + 1)] = static_cast<png_byte>(px[x] >> 8);
      row[static_cast<size_t>(3 * x + 2)] = static_cast<png_byte>(px[x]);
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// Owns the surface and context; writes the PNG atomically.
class Canvas {
 public:
  Canvas(int w, int h)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h)), cr_(cairo_create(surface_)) {
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
  }
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() const { return cr_; }
  std::string png(const std::string& what) {
    cairo_surface_flush(surface_);
    std::string out;
    if (!encode_png(surface_, out)) throw OutputError(fmt::format("cannot encode the PNG {}", what));
    return out;
  }
  void save(const std::string& path) { write_file_atomically(path, png(path)); }

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

void draw_walls(cairo_t* cr, const View& v, const std::vector<Segment>& walls) {
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 3.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const Segment& s : walls) {
    const Vec2 a = v.px(s.a), b = v.px(s.b);
    cairo_move_to(cr, a.x, a.y);
    cairo_line_to(cr, b.x, b.y);
  }
  cairo_stroke(cr);
}

// Keeps the drawing below the caption band.
void clip_below_caption(cairo_t* cr, int w, int h) {
  cairo_rectangle(cr, 0, caption_px, w, h - caption_px);
  cairo_clip(cr);
}

void draw_caption(cairo_t* cr, const std::string& text) {
  cairo_reset_clip(cr);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 15.0);
  cairo_move_to(cr, margin_px, caption_px - 8.0);
  cairo_show_text(cr, text.c_str());
}

}  // namespace

std::string snapshot_png(const SnapshotScene& sc, Colouring colour) {
  int w = 0, h = 0;
  const View v = make_view(sc.view_lo, sc.view_hi, w, h);
  Canvas canvas(w, h);
  cairo_t* cr = canvas.cr();
  clip_below_caption(cr, w, h);
  cairo_set_line_width(cr, 0.6);
  int64_t begin = 0;
  for (size_t i = 0; i < sc.ends.size(); ++i) {
    for (int64_t k = begin; k < sc.ends[i]; ++k) {
      const Vec2 p = v.px(sc.vertices[static_cast<size_t>(k)]);
      if (k == begin) cairo_move_to(cr, p.x, p.y);
      else cairo_line_to(cr, p.x, p.y);
    }
    cairo_close_path(cr);
    begin = sc.ends[i];
    // species: the first layer colours in turn, contrasting neighbours
    const Rgb c = colour == Colouring::layer ? layer_colours[static_cast<size_t>(std::clamp(sc.layer[i], 0, 9))]
                  : colour == Colouring::species
                      ? layer_colours[sc.species.empty() ? 0 : static_cast<size_t>(sc.species[i]) % layer_colours.size()]
                      : scale_colour(sc.speed[i] / sc.speed_scale);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_stroke(cr);
  }
  draw_walls(cr, v, sc.walls);
  draw_caption(cr, sc.caption);
  return canvas.png("of the snapshot");
}

void render_snapshot_png(const std::string& path, const SnapshotScene& sc, Colouring colour) {
  write_file_atomically(path, snapshot_png(sc, colour));
}

void render_shape_png(const std::string& path, const std::vector<Vec2>& outline, const Decoration& cover,
                      const std::string& caption) {
  const double reach = 1.08 * cover.max_reach;
  int w = 0, h = 0;
  const View v = make_view({-reach, -reach}, {reach, reach}, w, h);
  Canvas canvas(w, h);
  cairo_t* cr = canvas.cr();
  clip_below_caption(cr, w, h);
  for (size_t k = 0; k < outline.size(); ++k) {
    const Vec2 p = v.px(outline[k]);
    if (k == 0) cairo_move_to(cr, p.x, p.y);
    else cairo_line_to(cr, p.x, p.y);
  }
  cairo_close_path(cr);
  cairo_set_source_rgb(cr, 0.85, 0.82, 0.74);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1.0);
  for (const SubSphere& s : cover.subspheres) {
    const Vec2 c = v.px(s.offset);
    cairo_new_sub_path(cr);
    cairo_arc(cr, c.x, c.y, s.radius * v.scale, 0.0, 2.0 * std::numbers::pi);
    cairo_set_source_rgba(cr, 0.2, 0.4, 0.8, 0.25);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.15, 0.3, 0.65);
    cairo_stroke(cr);
    cairo_arc(cr, c.x, c.y, 1.5, 0.0, 2.0 * std::numbers::pi);
    cairo_fill(cr);
  }
  const Vec2 o = v.px({0.0, 0.0});  // the centroid
  cairo_set_source_rgb(cr, 0.8, 0.1, 0.1);
  cairo_set_line_width(cr, 1.5);
  cairo_move_to(cr, o.x - 6.0, o.y);
  cairo_line_to(cr, o.x + 6.0, o.y);
  cairo_move_to(cr, o.x, o.y - 6.0);
  cairo_line_to(cr, o.x, o.y + 6.0);
  cairo_stroke(cr);
  draw_caption(cr, caption);
  canvas.save(path);
}

void render_heatmap_png(const std::string& path, const Grid& g, const std::vector<double>& values,
                        const std::vector<Segment>& walls, Vec2 view_lo, Vec2 view_hi, double lo, double hi,
                        const std::string& title) {
  int w = 0, h = 0;
  const View v = make_view(view_lo, view_hi, w, h);
  Canvas canvas(w, h);
  cairo_t* cr = canvas.cr();
  clip_below_caption(cr, w, h);
  const double range = hi > lo ? hi - lo : 1.0;
  // Cells snapped to whole pixels without antialiasing: neighbours meet without seams.
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const Vec2 a = v.px(g.origin + Vec2{ix * g.cell, (iy + 1) * g.cell});
      const Vec2 b = v.px(g.origin + Vec2{(ix + 1) * g.cell, iy * g.cell});
      const Rgb c = scale_colour((values[static_cast<size_t>(iy * g.nx + ix)] - lo) / range);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_rectangle(cr, std::round(a.x), std::round(a.y), std::round(b.x) - std::round(a.x),
                      std::round(b.y) - std::round(a.y));
      cairo_fill(cr);
    }
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  draw_walls(cr, v, walls);
  draw_caption(cr, fmt::format("{}   (dark {:.3g} .. bright {:.3g})", title, lo, hi));
  canvas.save(path);
}

}  // namespace sipdem
