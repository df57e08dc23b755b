// sipdem check (validate a case, print it resolved) and sipdem shape (a shape's
// properties, its sub-sphere decoration and the cover's geometry).
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "sipdem/geometry/cover.hpp"
#include "sipdem/geometry/decoration.hpp"
#include "sipdem/geometry/polygon.hpp"
#include "sipdem/io/output_files.hpp"
#include "sipdem/io/snapshot.hpp"
#include "sipdem/measure/outline.hpp"

namespace sipdem::cli {

int report_errors(const LoadedCase& c) {
  for (const CaseError& e : c.errors) fmt::print(stderr, "error: {}\n", e.text());
  fmt::print(stderr, "nothing was written.\n");
  return exit_bad_input;
}

namespace {

struct ShapeOptions {
  std::string case_path;
  std::string shape = "polygon";
  int sides = 6;
  bool circle = false;
  double aspect_ratio = 2.0;
  std::string vertices_file;
  double area = 6.5e-6, ds = 3.6e-4;
  std::string placement = "on_border";
  std::string circle_cover = "disc";
  std::string png;
};

int check_case(const std::string& path, const std::vector<std::string>& sets) {
  const LoadedCase lc = load_case(path, sets);
  if (!lc.ok()) return report_errors(lc);
  fmt::print("# {} is valid. Resolved settings:\n{}", path, describe_resolved(lc.resolved));
  return exit_ok;
}

// The shape's case: a case file's particles, or one built from the options (a single
// particle, so no hopper limit applies); either way validated as a case is.
LoadedCase shape_case(const ShapeOptions& o) {
  if (!o.case_path.empty()) return load_case(o.case_path, {"particles.count=1"});
  std::vector<std::string> sets = {fmt::format("particles.shape=\"{}\"", o.circle ? "circle" : o.shape),
                                   fmt::format("particles.area={}", o.area),
                                   fmt::format("subspheres.diameter={}", o.ds),
                                   fmt::format("subspheres.placement=\"{}\"", o.placement),
                                   fmt::format("subspheres.circle=\"{}\"", o.circle_cover)};
  if (o.shape == "polygon") sets.push_back(fmt::format("particles.sides={}", o.sides));
  if (o.shape == "rectangle") sets.push_back(fmt::format("particles.aspect_ratio={}", o.aspect_ratio));
  if (!o.vertices_file.empty()) sets.push_back(fmt::format("particles.vertices_file=\"{}\"", o.vertices_file));
  return parse_case("[particles]\ncount = 1\n", "sipdem shape", sets);
}

int print_shape(const ShapeOptions& o) {
  const LoadedCase lc = shape_case(o);
  if (!lc.ok()) return report_errors(lc);
  const ResolvedCase& r = lc.resolved;
  const ShapeProperties& p = r.props;
  const bool circle = r.shape.sides == 0;
  const bool regular = r.shape.outline.empty();
  const Decoration& d = r.decoration;
  const CoverGeometry& g = r.cover;
  const bool disc = d.per_side == 0;
  const std::string placement = to_string(r.def.subspheres.placement);
  fmt::print("shape                 {}\n", circle    ? std::string("circle")
                                           : regular ? fmt::format("regular {}-gon", r.shape.sides)
                                                     : shape_name(r.def.particles));
  fmt::print("area                  {:.6g} m^2\n", p.area);
  fmt::print("circumradius          {:.6g} m{}\n", p.circumradius, regular ? "" : "  (farthest vertex from the centroid)");
  if (regular) fmt::print("inradius              {:.6g} m\n", p.inradius);
  if (!circle) fmt::print("side                  {:.6g} m{}\n", p.side, regular ? "" : "  (shortest)");
  fmt::print("perimeter             {:.6g} m\n", p.perimeter);
  fmt::print("equivalent diameter   {:.6g} m  (sqrt(4A/pi))\n", p.equivalent_diameter);
  fmt::print("hydraulic diameter    {:.6g} m  (4A/P)\n", p.hydraulic_diameter);
  fmt::print("roundness             {:.6f}  (4 pi A / P^2)\n", p.roundness);
  fmt::print("aspect ratio          {:.6f}  (long / short side of the smallest bounding rectangle)\n", p.aspect_ratio);
  fmt::print("convexity             {:.6f}  (A / convex hull area)\n", p.convexity);
  fmt::print("circularity           {:.6f}  (d_eq / circumscribed diameter about the centroid)\n", p.circularity);
  fmt::print("polar moment / area   {:.6g} m^2  (J/A about the centroid)\n", p.polar_moment_per_area);
  if (!regular) {
    fmt::print("vertices              {} (about the centroid, m):", r.shape.outline.size());
    for (const Vec2 v : r.shape.outline) fmt::print(" ({:.6g}, {:.6g})", v.x, v.y);
    fmt::print("\n");
  }
  if (disc)
    fmt::print("sub-spheres           1 of diameter {:.6g} m, one disc\n", 2.0 * p.circumradius);
  else
    fmt::print("sub-spheres           {} of diameter {:.6g} m, {}{} ({} on the longest straight run)\n",
               d.subspheres.size(), r.def.subspheres.diameter, placement, circle ? " ring" : "", d.per_side);
  fmt::print("bounding radius       {:.6g} m\n", d.max_reach);
  if (!r.spheropolygon.core.empty())
    fmt::print("spheropolygon core    {} vertices, {} convex piece{}, rounding {:.6g} m\n", r.spheropolygon.core.size(),
               r.spheropolygon.piece_count(), r.spheropolygon.piece_count() > 1 ? "s" : "", r.spheropolygon.rounding);
  fmt::print("envelope area         {:.6g} m^2  ({:+.2f} % of A; centre polygon dilated by d_s/2)\n", g.envelope_area,
             100.0 * (g.envelope_area / p.area - 1.0));
  fmt::print("envelope diameter     {:.6g} m  (sqrt(4 A_env/pi), {:.4f} d_eq)\n", g.envelope_equivalent_diameter,
             g.envelope_equivalent_diameter / p.equivalent_diameter);
  fmt::print("union of the discs    {:.6g} m^2  ({:+.2f} % of A; the envelope less the scallops)\n", g.union_area,
             100.0 * (g.union_area / p.area - 1.0));
  if (disc) {
    fmt::print("spacing               none (one disc)\n");
  } else {
    fmt::print("spacing               {:.6f} d_s  (largest centre distance of neighbours)\n", g.spacing_over_ds);
    fmt::print("groove angle          {:.4f} deg  (asin(s / 2 d_s): tilt of a resting same-size sub-sphere)\n",
               g.groove_angle * 180.0 / std::numbers::pi);
    fmt::print("groove depth          {:.6f} d_s  (1 - sqrt(1 - (s / 2 d_s)^2))\n", g.groove_depth_over_ds);
  }
  if (!o.png.empty()) {
    const std::vector<Vec2> outline =
        circle ? regular_polygon_vertices(circle_outline_sides, p.area) : shape_vertices(r.shape);
    try {
      render_shape_png(o.png, outline, d,
                       fmt::format("{}: {} sub-spheres of d_s = {:.3g} mm, {}", shape_name(r.def.particles),
                                   d.subspheres.size(), 1e3 * r.def.subspheres.diameter, placement));
    } catch (const OutputError& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return exit_runtime;
    }
    fmt::print("picture               {}\n", o.png);
  }
  return exit_ok;
}

}  // namespace

void add_check_command(CLI::App& app, int& rc) {
  struct Options {
    std::string case_path;
    std::vector<std::string> sets;
  };
  auto o = std::make_shared<Options>();
  auto* check = app.add_subcommand("check", "validate a case file and print the resolved settings");
  check->add_option("case", o->case_path, "case file (TOML)")->required();
  check->add_option("--set", o->sets, "override a case key");
  check->callback([o, &rc] { rc = check_case(o->case_path, o->sets); });
}

void add_shape_command(CLI::App& app, int& rc) {
  auto o = std::make_shared<ShapeOptions>();
  auto* shape = app.add_subcommand("shape", "print the properties of a particle shape and its cover");
  auto* from_case = shape->add_option("--case", o->case_path, "take the shape and cover of this case file's [particles]");
  shape->add_option("--shape", o->shape, "polygon, circle, rectangle or vertices")
      ->check(CLI::IsMember({"polygon", "circle", "rectangle", "vertices"}));
  shape->add_option("--sides", o->sides, "polygon sides (3..64)")->check(CLI::Range(3, 64));
  shape->add_flag("--circle", o->circle, "a circle instead of a polygon");
  shape->add_option("--aspect-ratio", o->aspect_ratio, "rectangle: long side / short side (>= 1)")
      ->check(CLI::Range(1.0, 1e6));
  shape->add_option("--vertices-file", o->vertices_file, "vertices: one x,y per line");
  shape->add_option("--area", o->area, "area, m^2")->check(CLI::PositiveNumber);
  shape->add_option("--ds", o->ds, "sub-sphere diameter, m")->check(CLI::PositiveNumber);
  shape->add_option("--placement", o->placement, "on_border, inset or equal_area")
      ->check(CLI::IsMember({"on_border", "inset", "equal_area"}));
  shape->add_option("--circle-cover", o->circle_cover, "a circle's cover: disc or ring")
      ->check(CLI::IsMember({"disc", "ring"}));
  shape->add_option("--png", o->png, "draw the shape with its cover into this PNG");
  for (CLI::Option* opt : shape->get_options())  // a case gives every one of them
    if (opt != from_case && opt->get_name() != "--png" && opt->get_name() != "--help") from_case->excludes(opt);
  shape->callback([o, &rc] {
    if (!o->vertices_file.empty()) o->shape = "vertices";
    rc = print_shape(*o);
  });
}

}  // namespace sipdem::cli
