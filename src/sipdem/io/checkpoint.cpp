#include "sipdem/io/checkpoint.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include <fmt/format.h>

#include "sipdem/geometry/polygon.hpp"
#include "sipdem/geometry/simple_polygon.hpp"
#include "sipdem/scenario/scenarios.hpp"
#include "sipdem/scenario/silo_measures.hpp"

namespace sipdem {

namespace {

constexpr std::string_view magic = "SIPDEMCK";
static_assert(checkpoint_header_size == magic.size() + 4 + 8 + 8);  // mark, version, fingerprint, length

// ---- writing, one function per part of the state ----

void put_vec2(ByteWriter& w, Vec2 v) {
  w.f64(v.x);
  w.f64(v.y);
}

void put_hosts(ByteWriter& w, const Hosts& h) {
  for (const auto* v : host_doubles(h)) w.f64s(*v);
  for (const auto* v : host_ints(h)) w.i32s(*v);
  w.vec(h.free_response, [&](const FreeResponse& fr) {
    for (const Vec2* v : response_maps(fr)) put_vec2(w, *v);
  });
}

void put_subs(ByteWriter& w, const SubSpheres& b) {
  for (const auto* v : base_doubles(b)) w.f64s(*v);
  for (const auto* v : free_vec2s(b)) w.vec(*v, [&](Vec2 p) { put_vec2(w, p); });
  w.vec(b.free_sub_state, [&](const FreeSubSphereState& o) {
    for (auto f : free_sub_state_fields) put_vec2(w, o.*f);
  });
  for (const auto* v : base_ints(b)) w.i32s(*v);
  for (const auto* v : free_ints(b)) w.vec(*v, [&](int16_t x) { w.i32(x); });  // as int32, format 6
}

void put_world(ByteWriter& w, const World& world) {
  put_hosts(w, world.hosts);
  put_subs(w, world.subs);
  w.vec(world.walls, [&](const Wall& wl) {
    put_vec2(w, wl.a);
    put_vec2(w, wl.b);
    w.f64(wl.friction);
    w.boolean(wl.active);
    w.f64(wl.radius);
  });
  w.vec(world.shapes, [&](const HostShape& s) {
    w.i32(s.shape.sides);
    w.f64(s.shape.area);
    w.vec(s.shape.outline, [&](Vec2 v) { put_vec2(w, v); });
    w.vec(s.decoration.subspheres, [&](const SubSphere& ss) {
      put_vec2(w, ss.offset);
      w.f64(ss.radius);
    });
    w.f64(s.decoration.max_reach);
    w.i32(s.decoration.per_side);
    w.f64(s.mass);
    w.f64(s.inertia);
    w.vec(s.spheropolygon.core, [&](Vec2 v) { put_vec2(w, v); });
    w.f64(s.spheropolygon.rounding);
    w.i32(s.species);
  });
  put_vec2(w, world.gravity);
  w.f64(world.time);
}

// Records of N tangential springs each, a (key, xi) pair per spring in order (ManifoldHistory,
// PieceHistory); a record's other fields are not saved.
template <class R, size_t N>
void put_spring_records(ByteWriter& w, const std::vector<R>& v, int32_t (R::*key)[N], double (R::*xi)[N]) {
  w.vec(v, [&](const R& m) {
    for (size_t q = 0; q < N; ++q) {
      w.i32((m.*key)[q]);
      w.f64((m.*xi)[q]);
    }
  });
}
template <class R, size_t N>
std::vector<R> get_spring_records(ByteReader& r, int32_t (R::*key)[N], double (R::*xi)[N]) {
  return r.vec<R>(12 * N, [&] {
    R m;
    for (size_t q = 0; q < N; ++q) {
      (m.*key)[q] = r.i32();
      (m.*xi)[q] = r.f64();
    }
    return m;
  });
}

void put_list(ByteWriter& w, const NeighborList& l) {
  w.i32s(l.row_begin);
  w.i32s(l.partner);
  w.f64s(l.history);
  w.i32s(l.col_begin);
  w.i32s(l.col_pair);
  w.i32s(l.wall_begin);
  w.i32s(l.wall);
  w.f64s(l.wall_history);
  for (const auto* v : {&l.manifold_history, &l.wall_manifold_history})
    put_spring_records(w, *v, &ManifoldHistory::feature, &ManifoldHistory::xi);
  for (const auto* v : {&l.piece_history, &l.wall_piece_history})
    put_spring_records(w, *v, &PieceHistory::key, &PieceHistory::xi);
  w.f64s(l.x_ref);
  w.f64s(l.y_ref);
  w.f64s(l.angle_ref);
  w.f64(l.skin);
  w.f64(l.deviation_ref);
  w.i64(l.builds);
}

// The spare list and the pair-force scratch are not saved: the next build overwrites
// every field of the spare but `builds` (taken from the current list), and the contact
// stage overwrites every pair force before the gather reads it.
void put_springs(ByteWriter& w, const std::vector<RestoringSpring>& springs) {
  w.vec(springs, [&](const RestoringSpring& r) {
    w.f64(r.m_p);
    w.f64(r.k_r);
    w.f64(r.eta_r);
  });
}
std::vector<RestoringSpring> get_springs(ByteReader& r) {
  return r.vec<RestoringSpring>(3 * 8, [&] {
    RestoringSpring sp;
    sp.m_p = r.f64();
    sp.k_r = r.f64();
    sp.eta_r = r.f64();
    return sp;
  });
}

void put_stepper(ByteWriter& w, const Stepper& s) {
  w.u8(static_cast<uint8_t>(s.model));
  w.u8(static_cast<uint8_t>(s.representation));
  w.f64(s.dt);
  w.f64(s.drag);
  w.f64(s.contact.k_n);
  w.f64(s.contact.k_t);
  w.f64(s.contact.zeta);
  w.f64(s.contact.zeta_wall);
  w.f64(s.contact.mu);
  w.u8(static_cast<uint8_t>(s.contact.damping));
  w.f64s(s.contact.pair_mu);
  w.i32(s.contact.species);
  put_springs(w, s.siphpm.springs);
  w.f64(s.siphpm.k_c);
  w.boolean(s.siphpm.reaction);
  w.u8(static_cast<uint8_t>(s.siphpm.integrator));
  w.f64(s.neighbor.skin);
  put_vec2(w, s.neighbor.lo);
  put_vec2(w, s.neighbor.hi);
  put_list(w, s.list);
  w.f64(s.max_deviation);
}


void put_heap_side(ByteWriter& w, const std::optional<HeapSide>& s) {
  w.boolean(s.has_value());
  if (!s) return;
  w.f64(s->angle_deg);
  w.f64(s->fit.slope);
  w.f64(s->fit.intercept);
  w.f64(s->fit.r2);
  w.i32(s->fit.points);
}

void put_result(ByteWriter& w, const RunResult& r) {
  w.i32(r.inserted);
  w.i32(r.discharged);
  w.i32(r.in_bed);
  w.i32(r.reinserted);
  w.i64(r.steps);
  w.i64(r.subsphere_steps);
  w.i64(r.neighbor_builds);
  w.f64(r.t_end);
  w.f64(r.t_open);
  w.f64(r.settle_rms_speed);
  w.f64(r.voidage_at_opening);
  w.boolean(r.clogged);
  w.text(r.stop_reason);
  w.f64s(r.exit_times);
  w.vec(r.exit_species, [&](int32_t k) { w.i32(k); });
  w.f64(r.discharged_mass);
  w.vec(r.avalanches, [&](const Avalanche& a) {
    w.f64(a.start);
    w.f64(a.end);
    w.i32(a.size);
    w.f64(a.clog_duration);
    w.vec(a.arch, [&](const ArchGrain& g) {
      w.i32(g.id);
      w.f64(g.x);
      w.f64(g.y);
      w.f64(g.angle);
    });
  });
  put_outlet(w, r.outlet);
  put_heap_side(w, r.heap.left);
  put_heap_side(w, r.heap.right);
  w.f64(r.max_overlap_ds);
  w.f64(r.max_dzeta_ds);
  w.u64(r.fingerprint);
}

void put_state(ByteWriter& w, const RunState& st) {
  w.text(st.scenario->name);
  put_world(w, st.world);
  put_stepper(w, st.stepper);
  w.u8(static_cast<uint8_t>(st.phase));
  w.f64(st.next_series);
  w.f64(st.next_frame);
  w.i32(st.next_frame_index);
  w.i64(st.pending_since);
  w.vec(st.counted, [&](char c) { w.boolean(c != 0); });
  put_result(w, st.result);
  w.boolean(st.done);
  st.scenario->put_scene(w, st);
}

// ---- reading, the same order ----

template <class E>
E get_enum(ByteReader& r, uint8_t last, const char* what) {
  const uint8_t v = r.u8();
  if (v > last) throw DecodeError(fmt::format("{} holds the unknown value {}", what, v));
  return static_cast<E>(v);
}

// A count or flag the state keeps in two bytes, stored in four.
int16_t get_i16(ByteReader& r) {
  const int32_t v = r.i32();
  if (v < INT16_MIN || v > INT16_MAX) throw DecodeError(fmt::format("a sub-sphere count holds {}: corrupt", v));
  return static_cast<int16_t>(v);
}

Vec2 get_vec2(ByteReader& r) {
  const double x = r.f64();
  return {x, r.f64()};
}

void get_hosts(ByteReader& r, Hosts& h) {
  for (auto* v : host_doubles(h)) *v = r.f64s();
  for (auto* v : host_ints(h)) *v = r.i32s();
  static_assert(sizeof(FreeResponse) == 4 * sizeof(Vec2));  // the four maps, no padding
  h.free_response = r.vec<FreeResponse>(sizeof(FreeResponse), [&] {
    FreeResponse fr;
    for (Vec2* v : response_maps(fr)) *v = get_vec2(r);
    return fr;
  });
}

void get_subs(ByteReader& r, SubSpheres& b) {
  for (auto* v : base_doubles(b)) *v = r.f64s();
  for (auto* v : free_vec2s(b)) *v = r.vec<Vec2>(16, [&] { return get_vec2(r); });
  b.free_sub_state = r.vec<FreeSubSphereState>(sizeof(Vec2) * free_sub_state_fields.size(), [&] {
    FreeSubSphereState o;
    for (auto f : free_sub_state_fields) o.*f = get_vec2(r);
    return o;
  });
  for (auto* v : base_ints(b)) *v = r.i32s();
  for (auto* v : free_ints(b)) *v = r.vec<int16_t>(4, [&] { return get_i16(r); });
  b.free_state = !b.free_sub_state.empty();
}

void get_world(ByteReader& r, World& world) {
  get_hosts(r, world.hosts);
  get_subs(r, world.subs);
  world.walls = r.vec<Wall>(8 * 6 + 1, [&] {
    Wall wl;
    wl.a = get_vec2(r);
    wl.b = get_vec2(r);
    wl.friction = r.f64();
    wl.active = r.boolean();
    wl.radius = r.f64();
    return wl;
  });
  world.shapes = r.vec<HostShape>(4 + 8 + 8 + 8 + 8 + 4 + 8 + 8 + 8 + 8 + 4, [&] {
    HostShape s;
    s.shape.sides = r.i32();
    s.shape.area = r.f64();
    s.shape.outline = r.vec<Vec2>(16, [&] { return get_vec2(r); });
    s.decoration.subspheres = r.vec<SubSphere>(24, [&] {
      SubSphere ss;
      ss.offset = get_vec2(r);
      ss.radius = r.f64();
      return ss;
    });
    s.decoration.max_reach = r.f64();
    s.decoration.per_side = r.i32();
    s.mass = r.f64();
    s.inertia = r.f64();
    std::vector<Vec2> core = r.vec<Vec2>(16, [&] { return get_vec2(r); });
    const double rounding = r.f64();
    s.species = r.i32();
    if (core.size() > static_cast<size_t>(kMaxCoreVertices))
      throw DecodeError(fmt::format("a spheropolygon core of {} vertices: corrupt", core.size()));
    if (core.size() >= 3 && outline_fault(core))
      throw DecodeError("a spheropolygon core that is not a simple polygon: corrupt");
    if (core.size() >= 3 && !(polygon_area(core) > 0.0))
      throw DecodeError("a spheropolygon core that is not counter-clockwise: corrupt");
    try {
      s.spheropolygon = spheropolygon_of_core(std::move(core), rounding);  // normals and pieces derived, not saved
    } catch (const std::invalid_argument& e) {
      throw DecodeError(fmt::format("a spheropolygon core the engine cannot split into convex pieces ({}): corrupt", e.what()));
    }
    return s;
  });
  world.gravity = get_vec2(r);
  world.time = r.f64();
}

void get_list(ByteReader& r, NeighborList& l) {
  l.row_begin = r.i32s();
  l.partner = r.i32s();
  l.history = r.f64s();
  l.col_begin = r.i32s();
  l.col_pair = r.i32s();
  l.wall_begin = r.i32s();
  l.wall = r.i32s();
  l.wall_history = r.f64s();
  for (auto* v : {&l.manifold_history, &l.wall_manifold_history})
    *v = get_spring_records(r, &ManifoldHistory::feature, &ManifoldHistory::xi);
  for (auto* v : {&l.piece_history, &l.wall_piece_history})
    *v = get_spring_records(r, &PieceHistory::key, &PieceHistory::xi);
  l.x_ref = r.f64s();
  l.y_ref = r.f64s();
  l.angle_ref = r.f64s();
  l.skin = r.f64();
  l.deviation_ref = r.f64();
  l.builds = r.i64();
}

void get_stepper(ByteReader& r, Stepper& s) {
  s.model = get_enum<Model>(r, static_cast<uint8_t>(Model::siphpm), "the model");
  s.representation =
      get_enum<Representation>(r, static_cast<uint8_t>(Representation::spheropolygon), "the representation");
  s.dt = r.f64();
  s.drag = r.f64();
  s.contact.k_n = r.f64();
  s.contact.k_t = r.f64();
  s.contact.zeta = r.f64();
  s.contact.zeta_wall = r.f64();
  s.contact.mu = r.f64();
  s.contact.damping = get_enum<Damping>(r, static_cast<uint8_t>(Damping::per_host_pair), "the damping rule");
  s.contact.pair_mu = r.f64s();
  s.contact.species = r.i32();
  s.siphpm.springs = get_springs(r);
  s.siphpm.k_c = r.f64();
  s.siphpm.reaction = r.boolean();
  s.siphpm.integrator =
      get_enum<RestoringIntegrator>(r, static_cast<uint8_t>(RestoringIntegrator::explicit_), "the integrator");
  s.neighbor.skin = r.f64();
  s.neighbor.lo = get_vec2(r);
  s.neighbor.hi = get_vec2(r);
  s.neighbor.manifold_history = s.representation == Representation::spheropolygon;
  get_list(r, s.list);
  s.max_deviation = r.f64();
}


std::optional<HeapSide> get_heap_side(ByteReader& r) {
  if (!r.boolean()) return std::nullopt;
  HeapSide s;
  s.angle_deg = r.f64();
  s.fit.slope = r.f64();
  s.fit.intercept = r.f64();
  s.fit.r2 = r.f64();
  s.fit.points = r.i32();
  return s;
}

void get_result(ByteReader& r, RunResult& res) {
  res.inserted = r.i32();
  res.discharged = r.i32();
  res.in_bed = r.i32();
  res.reinserted = r.i32();
  res.steps = r.i64();
  res.subsphere_steps = r.i64();
  res.neighbor_builds = r.i64();
  res.t_end = r.f64();
  res.t_open = r.f64();
  res.settle_rms_speed = r.f64();
  res.voidage_at_opening = r.f64();
  res.clogged = r.boolean();
  res.stop_reason = r.text();
  res.exit_times = r.f64s();
  res.exit_species = r.vec<int32_t>(4, [&] { return r.i32(); });
  res.discharged_mass = r.f64();
  res.avalanches = r.vec<Avalanche>(8 * 3 + 4 + 8, [&] {
    Avalanche a;
    a.start = r.f64();
    a.end = r.f64();
    a.size = r.i32();
    a.clog_duration = r.f64();
    // a braced list is read left to right: id, x, y, angle
    a.arch = r.vec<ArchGrain>(4 + 8 * 3, [&] { return ArchGrain{r.i32(), r.f64(), r.f64(), r.f64()}; });
    return a;
  });
  res.outlet = get_outlet(r);
  res.heap.left = get_heap_side(r);
  res.heap.right = get_heap_side(r);
  res.max_overlap_ds = r.f64();
  res.max_dzeta_ds = r.f64();
  res.fingerprint = r.u64();
}

void get_state(ByteReader& r, RunState& st) {
  const std::string name = r.text();
  st.scenario = find_scenario(name);
  if (!st.scenario) throw DecodeError(fmt::format("written by the scenario \"{}\", which this sipdem does not know", name));
  get_world(r, st.world);
  get_stepper(r, st.stepper);
  st.phase = get_enum<Phase>(r, static_cast<uint8_t>(Phase::discharge), "the phase");
  st.next_series = r.f64();
  st.next_frame = r.f64();
  st.next_frame_index = r.i32();
  st.pending_since = r.i64();
  st.counted = r.vec<char>(1, [&] { return static_cast<char>(r.boolean()); });
  get_result(r, st.result);
  st.done = r.boolean();
  st.scenario->get_scene(r, st);
}

// ---- consistency: the indices the stepper follows must stay inside their arrays ----

void require(bool ok, const char* what) {
  if (!ok) throw DecodeError(fmt::format("inconsistent state: {}", what));
}

bool same_size(size_t n, std::initializer_list<size_t> sizes) {
  for (size_t s : sizes)
    if (s != n) return false;
  return true;
}

// Every array of the list (host_doubles, free_ints, ...) holds n entries.
template <class Arrays>
bool all_sized(const Arrays& arrays, size_t n) {
  return std::all_of(arrays.begin(), arrays.end(), [n](const auto* v) { return v->size() == n; });
}

// A CSR offset array of n + 1 entries rising from 0 to `total`.
bool valid_offsets(const std::vector<int32_t>& v, size_t n, size_t total) {
  if (v.size() != n + 1 || v.front() != 0 || static_cast<size_t>(v.back()) != total) return false;
  for (size_t i = 0; i < n; ++i)
    if (v[i] > v[i + 1]) return false;
  return true;
}

bool all_below(const std::vector<int32_t>& v, size_t n) {
  for (int32_t x : v)
    if (x < 0 || static_cast<size_t>(x) >= n) return false;
  return true;
}

// siphpm: a sub-sphere that is not perturbed follows its host's free response exactly (no
// offset, placed at its body-frame offset, no force sums), and all are perturbed where
// the free response is not used; else the offsets would be lost or misread.
void require_perturbed_set(const RunState& st) {
  const SubSpheres& b = st.world.subs;
  if (!b.free_state) return;
  const bool all = steps_every_subsphere(st.stepper.siphpm);
  bool ok = true;
  for (size_t m = 0; m < b.size() && ok; ++m) {
    if (b.perturbed[m] == 1) continue;
    ok = !all && b.perturbed[m] == 0 && b.placement_offset[m].x == b.ox[m] && b.placement_offset[m].y == b.oy[m] &&
         b.touching[m] == 0;
    for (auto f : free_sub_state_fields)
      ok = ok && (b.free_sub_state[m].*f).x == 0.0 && (b.free_sub_state[m].*f).y == 0.0;
  }
  require(ok, "a sub-sphere that is not perturbed holds an offset or a force of its own");
}

void validate(const RunState& st) {
  const World& w = st.world;
  const Hosts& h = w.hosts;
  const SubSpheres& b = w.subs;
  const size_t nh = h.size(), ns = b.size();
  require(all_sized(host_doubles(h), nh) && all_sized(host_ints(h), nh), "the host arrays differ in length");
  const size_t nf = b.free_state ? ns : 0;  // the free-motion arrays: all sub-spheres or none
  require(all_sized(base_doubles(b), ns) && all_sized(base_ints(b), ns) && all_sized(free_vec2s(b), nf) &&
              b.free_sub_state.size() == nf && all_sized(free_ints(b), nf) &&
              h.free_response.size() == (b.free_state ? nh : 0) &&
              (b.free_state || ns == 0 || st.stepper.model == Model::rigid),
          "the sub-sphere arrays differ in length");
  require(all_below(h.shape, w.shapes.size()), "a host names a shape that does not exist");
  require(st.stepper.model == Model::rigid || st.stepper.siphpm.springs.size() == w.shapes.size(),
          "the restoring springs do not match the shapes");
  const ContactModel& cm = st.stepper.contact;
  const size_t species = static_cast<size_t>(std::max(cm.species, 0));
  require(cm.species >= 1 && (cm.pair_mu.empty() ? cm.species == 1 : cm.pair_mu.size() == species * species),
          "the pair friction table does not match the species");
  bool known = true;
  for (const HostShape& s : w.shapes) known = known && s.species >= 0 && static_cast<size_t>(s.species) < species;
  require(known && all_below(st.result.exit_species, species), "a shape or an exit names a species that does not exist");
  require(all_below(b.host, nh), "a sub-sphere names a host that does not exist");
  size_t next = 0;  // the sub-spheres of the hosts are contiguous, in host order
  for (size_t i = 0; i < nh; ++i) {
    require(h.sub_begin[i] >= 0 && static_cast<size_t>(h.sub_begin[i]) == next && h.sub_count[i] >= 0,
            "the sub-sphere ranges of the hosts are not contiguous");
    next += static_cast<size_t>(h.sub_count[i]);
    require(next <= ns, "a host's sub-spheres run past the end");
    for (size_t m = static_cast<size_t>(h.sub_begin[i]); m < next; ++m)
      require(static_cast<size_t>(b.host[m]) == i, "a sub-sphere is listed under another host");
  }
  require(next == ns, "some sub-spheres belong to no host");
  const NeighborList& l = st.stepper.list;
  const size_t np = l.partner.size();
  require(valid_offsets(l.row_begin, ns, np) && all_below(l.partner, ns) && l.history.size() == np,
          "the neighbour list does not match the sub-spheres");
  require(valid_offsets(l.col_begin, ns, np) && l.col_pair.size() == np && all_below(l.col_pair, np),
          "the neighbour list's transpose does not match it");
  require(valid_offsets(l.wall_begin, ns, l.wall.size()) && all_below(l.wall, w.walls.size()) &&
              l.wall_history.size() == l.wall.size(),
          "the wall list does not match the walls");
  require(same_size(l.x_ref.size(), {l.y_ref.size(), l.angle_ref.size()}), "the list's reference poses differ");
  // spheropolygon: one proxy sub-sphere per host, a core per shape, a record per pair
  const bool spheropolygon = st.stepper.representation == Representation::spheropolygon;
  bool cores = true;
  for (const HostShape& s : w.shapes) cores = cores && (s.spheropolygon.core.empty() != spheropolygon);
  require(cores && (!spheropolygon || (ns == nh && st.stepper.model == Model::rigid)),
          "the shapes or sub-spheres do not match the representation");
  require(l.manifold_history.size() == (spheropolygon ? np : 0) &&
              l.wall_manifold_history.size() == (spheropolygon ? l.wall.size() : 0),
          "the spheropolygon contact histories do not match the list");
  const bool pieces = spheropolygon && has_piece_shapes(w);
  require(l.piece_history.size() == (pieces ? np : 0) && l.wall_piece_history.size() == (pieces ? l.wall.size() : 0),
          "the spheropolygon piece contact histories do not match the list");
  require(st.counted.size() <= nh, "more exit flags than hosts");
  const RunResult& res = st.result;
  // in 64 bits: the stored counts are any int32 and their sums must not overflow
  const int64_t inserted = res.inserted, discharged = res.discharged, reinserted = res.reinserted;
  require(inserted >= 0 && discharged >= 0 && reinserted >= 0 && reinserted <= discharged &&
              discharged <= inserted + reinserted && static_cast<uint64_t>(inserted - discharged + reinserted) <= nh &&
              res.exit_times.size() == static_cast<size_t>(res.discharged) &&
              res.exit_species.size() == res.exit_times.size(),
          "the counts do not add up");
}

}  // namespace

uint64_t case_fingerprint(const ResolvedCase& c) {
  const HopperCase& d = c.def;
  ByteWriter w;
  w.u32(checkpoint_format_version);
  w.u64(d.simulation.seed);
  w.f64(c.dt);
  w.f64(d.simulation.end_time);
  if (d.simulation.skin) w.f64(*d.simulation.skin);  // "auto" follows from the rest
  w.u8(static_cast<uint8_t>(d.particles.shape));
  w.i32(d.particles.sides);
  w.vec(c.shape.outline, [&](Vec2 v) { put_vec2(w, v); });
  w.f64(d.particles.area);
  w.i32(d.particles.count);
  w.f64(d.particles.density);
  w.f64(d.particles.thickness);
  w.u8(static_cast<uint8_t>(d.particles.representation));
  w.f64(c.spheropolygon.rounding);
  w.u8(static_cast<uint8_t>(d.subspheres.model));
  w.f64(d.subspheres.diameter);
  w.u8(static_cast<uint8_t>(d.subspheres.placement));
  if (d.particles.shape == ShapeKind::circle) w.u8(static_cast<uint8_t>(d.subspheres.circle));  // a polygon's cover ignores it
  w.f64(d.subspheres.spacing);
  w.f64(d.subspheres.mass_fraction);
  put_springs(w, c.siphpm.springs);
  w.boolean(c.siphpm.reaction);
  w.u8(static_cast<uint8_t>(c.siphpm.integrator));
  w.f64(c.k_c);
  w.f64(c.zeta);
  w.f64(c.zeta_wall);
  w.f64(d.contact.friction);
  w.f64(d.contact.wall_friction);
  w.u8(static_cast<uint8_t>(d.contact.damping));
  w.f64(d.hopper.width);
  w.f64(d.hopper.height);
  w.f64(d.hopper.base_angle);
  w.f64(d.hopper.orifice);
  w.f64(d.hopper.clog_time);
  w.boolean(d.hopper.refill);
  w.u8(static_cast<uint8_t>(d.obstacle.shape));
  w.f64(d.obstacle.diameter);
  w.f64(d.obstacle.length);
  w.f64(d.obstacle.height);
  w.u8(static_cast<uint8_t>(d.clogging.unclog));
  w.f64(clog_detect_time(d));
  w.i32(d.clogging.avalanches);
  w.f64(d.clogging.blow_acceleration);
  w.f64(d.clogging.blow_duration);
  w.f64(d.clogging.vibrate_amplitude);
  w.f64(d.clogging.vibrate_frequency);
  w.f64(d.clogging.vibrate_duration);
  w.i32(d.outlet.bins);
  w.f64(d.outlet.band);
  w.f64(d.clogging.kinetic_energy_threshold);
  w.f64(d.output.series_interval);
  w.f64(d.output.frame_interval);
  w.vec(c.species, [&](const SpeciesDef& s) {  // the charge: every species' shape, material and share
    w.text(s.name);
    w.u8(static_cast<uint8_t>(s.particles.shape));
    w.i32(s.particles.sides);
    w.f64(s.particles.aspect_ratio);
    w.vec(s.particles.vertices, [&](Vec2 v) { put_vec2(w, v); });
    w.f64(s.particles.area);
    w.f64(s.particles.density);
    w.f64(s.friction);
    w.i32(s.count);
    w.u8(static_cast<uint8_t>(s.size_distribution));
    w.f64(s.spread);
  });
  return fnv1a64(w.bytes());
}

std::string encode_checkpoint(uint64_t case_fingerprint, const RunState& state,
                              const std::vector<OutputMark>& outputs) {
  ByteWriter payload;
  put_state(payload, state);
  payload.vec(outputs, [&](const OutputMark& m) {
    payload.text(m.name);
    payload.u64(m.bytes);
  });
  ByteWriter file;
  file.raw(magic);
  file.u32(checkpoint_format_version);
  file.u64(case_fingerprint);
  file.u64(payload.bytes().size());
  file.raw(payload.bytes());
  file.u32(crc32(file.bytes()));
  return file.take();
}

Checkpoint decode_checkpoint_payload(std::string_view payload) {
  ByteReader r(payload);
  Checkpoint cp;
  get_state(r, cp.state);
  cp.outputs = r.vec<OutputMark>(16, [&] {
    OutputMark m;
    m.name = r.text();
    m.bytes = r.u64();
    return m;
  });
  if (r.left() != 0) throw DecodeError(fmt::format("{} bytes follow the state: corrupt", r.left()));
  validate(cp.state);
  index_listed_subspheres(cp.state.world.hosts, cp.state.stepper.list);  // derived, not saved
  reset_clearances(cp.state.stepper.neighbor, cp.state.world.hosts.size(), cp.state.stepper.list);
  require_perturbed_set(cp.state);
  if (cp.state.stepper.model == Model::siphpm) {
    allocate_free_state(cp.state.world);
    index_perturbed_subspheres(cp.state.world, cp.state.stepper.siphpm, cp.state.stepper.free.perturbed);  // derived
  }
  return cp;
}

Checkpoint decode_checkpoint(std::string_view bytes, uint64_t expected_fingerprint) {
  if (bytes.size() < magic.size() || bytes.substr(0, magic.size()) != magic)
    throw DecodeError("not a sipdem checkpoint (no SIPDEMCK mark at the start)");
  if (bytes.size() < checkpoint_header_size + checkpoint_checksum_size)
    throw DecodeError(fmt::format("truncated: {} bytes, shorter than the {}-byte frame", bytes.size(),
                                  checkpoint_header_size + checkpoint_checksum_size));
  ByteReader head(bytes.substr(magic.size()));
  const uint32_t version = head.u32();
  if (version != checkpoint_format_version)
    throw DecodeError(fmt::format("format version {}, but this sipdem reads version {}: resume with the sipdem that "
                                  "wrote it, or start the run again with --force",
                                  version, checkpoint_format_version));
  const uint64_t fingerprint = head.u64();
  const uint64_t payload_size = head.u64();
  if (payload_size != bytes.size() - checkpoint_header_size - checkpoint_checksum_size)
    throw DecodeError(fmt::format("truncated or padded: its header announces {} payload bytes, the file holds {}",
                                  payload_size, bytes.size() - checkpoint_header_size - checkpoint_checksum_size));
  const size_t body = bytes.size() - checkpoint_checksum_size;
  ByteReader tail(bytes.substr(body));
  const uint32_t stored = tail.u32();
  if (stored != crc32(bytes.substr(0, body)))
    throw DecodeError("checksum mismatch: the file is corrupt");
  if (fingerprint != expected_fingerprint)
    throw DecodeError(fmt::format("written for another case (fingerprint {:016x}, this case has {:016x}): resume "
                                  "with the same case file and --set options, or start again with --force",
                                  fingerprint, expected_fingerprint));
  Checkpoint cp = decode_checkpoint_payload(bytes.substr(checkpoint_header_size, payload_size));
  cp.case_fingerprint = fingerprint;
  return cp;
}

}  // namespace sipdem
