#include "sipdem/world/world.hpp"

#include <cmath>
#include <utility>

namespace sipdem {

HostShape make_host_shape(const ShapeDef& shape, double subsphere_diameter, Placement placement, double density,
                          double thickness, CircleCover circle, double spacing) {
  HostShape s;
  s.shape = shape;
  s.decoration = decorate(shape, subsphere_diameter, placement, circle, spacing);
  s.mass = density * shape.area * thickness;
  s.inertia = density * thickness * shape.area * shape_properties(shape).polar_moment_per_area;
  return s;
}

HostShape make_spheropolygon_host_shape(const ShapeDef& shape, double rounding, double density, double thickness) {
  HostShape s;
  s.shape = shape;
  s.spheropolygon = spheropolygon_of(shape, rounding);
  const double reach = spheropolygon_reach(s.spheropolygon);
  s.decoration.subspheres = {SubSphere{{0.0, 0.0}, reach}};
  s.decoration.max_reach = reach;
  s.mass = density * shape.area * thickness;
  s.inertia = density * thickness * shape.area * shape_properties(shape).polar_moment_per_area;
  return s;
}

bool has_piece_shapes(const World& w) {
  for (const HostShape& s : w.shapes)
    if (s.spheropolygon.piece_count() > 1) return true;
  return false;
}

void add_host(World& w, int32_t shape, Vec2 position, double angle, int32_t layer) {
  const HostShape& s = w.shapes[static_cast<size_t>(shape)];
  Hosts& h = w.hosts;
  h.x.push_back(position.x);
  h.y.push_back(position.y);
  h.angle.push_back(angle);
  h.vx.push_back(0.0);
  h.vy.push_back(0.0);
  h.omega.push_back(0.0);
  h.fx.push_back(0.0);
  h.fy.push_back(0.0);
  h.torque.push_back(0.0);
  h.inv_mass.push_back(1.0 / s.mass);
  h.inv_inertia.push_back(1.0 / s.inertia);
  h.sub_begin.push_back(static_cast<int32_t>(w.subs.size()));
  h.sub_count.push_back(static_cast<int32_t>(s.decoration.subspheres.size()));
  h.mass.push_back(s.mass);
  h.reach.push_back(s.decoration.max_reach);
  h.id.push_back(static_cast<int32_t>(h.id.size()));
  h.layer.push_back(layer);
  h.shape.push_back(shape);

  SubSpheres& b = w.subs;
  const int32_t host = static_cast<int32_t>(h.size() - 1);
  for (const SubSphere& m : s.decoration.subspheres) {
    const Vec2 p = position + rotate(m.offset, angle);
    b.x.push_back(p.x);
    b.y.push_back(p.y);
    b.vx.push_back(0.0);
    b.vy.push_back(0.0);
    b.ox.push_back(m.offset.x);
    b.oy.push_back(m.offset.y);
    b.radius.push_back(m.radius);
    b.host.push_back(host);
  }
  if (b.free_state) allocate_free_state(w);
}

void allocate_free_state(World& w) {
  SubSpheres& b = w.subs;
  for (size_t m = b.placement_offset.size(); m < b.size(); ++m) b.placement_offset.push_back({b.ox[m], b.oy[m]});
  for (auto* v : free_vec2s(b)) v->resize(b.size(), Vec2{});
  b.free_sub_state.resize(b.size(), FreeSubSphereState{});
  for (auto* v : free_ints(b)) v->resize(b.size(), 0);
  w.hosts.free_response.resize(w.hosts.size());
  b.free_state = true;
}

void append_shifted_copy(World& w, const World& src, Vec2 offset) {
  const Hosts& h = src.hosts;
  for (size_t i = 0; i < h.size(); ++i) {
    add_host(w, h.shape[i], Vec2{h.x[i], h.y[i]} + offset, h.angle[i], h.layer[i]);
    w.hosts.vx.back() = h.vx[i];
    w.hosts.vy.back() = h.vy[i];
    w.hosts.omega.back() = h.omega[i];
  }
  for (Wall wl : src.walls) {
    wl.a += offset;
    wl.b += offset;
    w.walls.push_back(wl);
  }
}

namespace {
// new v[map[o]] = old v[o] for every kept entry o (map[o] >= 0): the one renumbering
// every array shares. `scratch` carries the storage from one array to the next.
template <class T>
void renumber(std::vector<T>& v, const std::vector<int32_t>& map, size_t new_size, std::vector<T>& scratch) {
  if (v.empty()) return;  // a free-motion array of a rigid world
  scratch.resize(new_size);
  for (size_t o = 0; o < map.size(); ++o)
    if (map[o] >= 0) scratch[static_cast<size_t>(map[o])] = v[o];
  v.swap(scratch);
}
}  // namespace

void reorder_hosts(World& w, const std::vector<int32_t>& order, std::vector<int32_t>& sub_map) {
  Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  // The new numbers: hosts as listed, their sub-spheres block by block in that order.
  std::vector<int32_t> host_map(h.size(), -1);
  sub_map.assign(b.size(), -1);
  int32_t next_sub = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t i = static_cast<size_t>(order[k]);
    host_map[i] = static_cast<int32_t>(k);
    for (int32_t q = 0; q < h.sub_count[i]; ++q) sub_map[static_cast<size_t>(h.sub_begin[i] + q)] = next_sub + q;
    h.sub_begin[i] = next_sub;
    next_sub += h.sub_count[i];
  }
  for (size_t m = 0; m < b.size(); ++m)
    if (sub_map[m] >= 0) b.host[m] = host_map[static_cast<size_t>(b.host[m])];

  const size_t n_hosts = order.size(), n_subs = static_cast<size_t>(next_sub);
  std::vector<double> scratch_d;
  std::vector<int32_t> scratch_i;
  for (auto* v : host_doubles(h)) renumber(*v, host_map, n_hosts, scratch_d);
  for (auto* v : host_ints(h)) renumber(*v, host_map, n_hosts, scratch_i);
  std::vector<FreeResponse> scratch_r;
  renumber(h.free_response, host_map, n_hosts, scratch_r);
  for (auto* v : base_doubles(b)) renumber(*v, sub_map, n_subs, scratch_d);
  std::vector<Vec2> scratch_v;
  for (auto* v : free_vec2s(b)) renumber(*v, sub_map, n_subs, scratch_v);
  std::vector<FreeSubSphereState> scratch_o;
  renumber(b.free_sub_state, sub_map, n_subs, scratch_o);
  for (auto* v : base_ints(b)) renumber(*v, sub_map, n_subs, scratch_i);
  std::vector<int16_t> scratch_s;
  for (auto* v : free_ints(b)) renumber(*v, sub_map, n_subs, scratch_s);
}

void size_host_rotations(HostRotations& out, size_t n) {
  out.cos.resize(n);
  out.sin.resize(n);
  out.anchor.resize(n, std::nan(""));
  out.anchor_cos.resize(n);
  out.anchor_sin.resize(n);
}

void compute_host_rotations(const Hosts& h, HostRotations& out) {
  size_host_rotations(out, h.size());
  const long n = static_cast<long>(h.size());
#pragma omp parallel for schedule(static)
  for (long il = 0; il < n; ++il) store_host_rotation(h, static_cast<size_t>(il), out);
}

void place_subspheres_rigidly(World& w, size_t host_begin, size_t host_end) {
  const Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  for (size_t i = host_begin; i < host_end; ++i) {
    const Vec2 X{h.x[i], h.y[i]};
    const Vec2 V{h.vx[i], h.vy[i]};
    const double om = h.omega[i];
    const size_t first = static_cast<size_t>(h.sub_begin[i]);
    // one sub-sphere at the centroid (a disc, a spheropolygon's proxy) needs no rotation, so no libm call
    const bool centred = h.sub_count[i] == 1 && b.ox[first] == 0.0 && b.oy[first] == 0.0;
    const Rotation rot = centred ? Rotation{1.0, 0.0} : host_rotation(h.angle[i]);
    const size_t end = first + static_cast<size_t>(h.sub_count[i]);
    for (size_t m = first; m < end; ++m) {
      const Vec2 r = rotate(Vec2{b.ox[m], b.oy[m]}, rot.cos, rot.sin);
      const Vec2 v = V + cross(om, r);
      b.x[m] = X.x + r.x;
      b.y[m] = X.y + r.y;
      b.vx[m] = v.x;
      b.vy[m] = v.y;
    }
  }
}

}  // namespace sipdem
