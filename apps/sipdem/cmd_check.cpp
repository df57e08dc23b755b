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

namespace sipdem::cli {

int report_errors(const LoadedCase& c) {
  for (const CaseError& e : c.errors) fmt::print(stderr, "error: {}\n", e.text());
  fmt::print(stderr, "nothing was written.\n");
  return exit_bad_input;
}

namespace {

int check_case(const std::string& path, const std::vector<std::string>& sets) {
  const LoadedCase lc = load_case(path, sets);
  if (!lc.ok()) return report_errors(lc);
  fmt::print("# {} is valid. Resolved settings:\n{}", path, describe_resolved(lc.resolved));
  return exit_ok;
}

int print_shape(int sides, bool circle, double area, double ds, const std::string& placement,
                const std::string& circle_cover) {
  const ShapeDef shape{circle ? 0 : sides, area};
  const ShapeProperties p = shape_properties(shape);
  const Placement pl = placement == "inset" ? Placement::inset
                       : placement == "equal_area" ? Placement::equal_area
                                                   : Placement::on_border;
  const bool disc = circle && circle_cover == "disc";
  if (!disc && ds >= 2.0 * p.inradius) {
    fmt::print(stderr, "error: --ds {} m is not smaller than the inscribed diameter {:.4g} m\n", ds, 2.0 * p.inradius);
    return exit_bad_input;
  }
  const Decoration d = decorate(shape, ds, pl, disc ? CircleCover::disc : CircleCover::ring);
  const CoverGeometry g = cover_geometry(d);
  fmt::print("shape                 {}\n", circle ? "circle" : fmt::format("regular {}-gon", sides));
  fmt::print("area                  {:.6g} m^2\n", p.area);
  fmt::print("circumradius          {:.6g} m\n", p.circumradius);
  fmt::print("inradius              {:.6g} m\n", p.inradius);
  if (!circle) fmt::print("side                  {:.6g} m\n", p.side);
  fmt::print("perimeter             {:.6g} m\n", p.perimeter);
  fmt::print("equivalent diameter   {:.6g} m  (sqrt(4A/pi))\n", p.equivalent_diameter);
  fmt::print("hydraulic diameter    {:.6g} m  (4A/P)\n", p.hydraulic_diameter);
  fmt::print("roundness             {:.6f}  (4 pi A / P^2)\n", p.roundness);
  fmt::print("polar moment / area   {:.6g} m^2  (J/A about the centroid)\n", p.polar_moment_per_area);
  if (disc)
    fmt::print("sub-spheres           1 of diameter {:.6g} m, one disc\n", 2.0 * p.circumradius);
  else
    fmt::print("sub-spheres           {} of diameter {:.6g} m, {}{} ({} per side)\n", d.subspheres.size(), ds,
               placement, circle ? " ring" : "", d.per_side);
  fmt::print("bounding radius       {:.6g} m\n", d.max_reach);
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
  struct Options {
    int sides = 6;
    double area = 6.5e-6, ds = 3.6e-4;
    bool circle = false;
    std::string placement = "on_border";
    std::string circle_cover = "disc";
  };
  auto o = std::make_shared<Options>();
  auto* shape = app.add_subcommand("shape", "print the properties of a particle shape");
  shape->add_option("--sides", o->sides, "polygon sides (3..64)")->check(CLI::Range(3, 64));
  shape->add_flag("--circle", o->circle, "a circle instead of a polygon");
  shape->add_option("--area", o->area, "area, m^2")->check(CLI::PositiveNumber);
  shape->add_option("--ds", o->ds, "sub-sphere diameter, m")->check(CLI::PositiveNumber);
  shape->add_option("--placement", o->placement, "on_border, inset or equal_area")
      ->check(CLI::IsMember({"on_border", "inset", "equal_area"}));
  shape->add_option("--circle-cover", o->circle_cover, "a circle's cover: disc or ring")
      ->check(CLI::IsMember({"disc", "ring"}));
  shape->callback([o, &rc] {
    rc = print_shape(o->sides, o->circle, o->area, o->ds, o->placement, o->circle_cover);
  });
}

}  // namespace sipdem::cli
