#include "views.hpp"

#include <cmath>
#include <stdexcept>

#include <pybind11/numpy.h>

#include "sipdem/integrate/stepper.hpp"
#include "sipdem/geometry/spheropolygon.hpp"
#include "sipdem/measure/contact_network.hpp"
#include "sipdem/physics/spheropolygon_forces.hpp"

namespace py = pybind11;

namespace sipdem::python {

struct ViewPin {
  std::shared_ptr<Simulation> owner;  // until detached
  std::vector<std::vector<double>*> doubles;
  std::vector<std::vector<int32_t>*> ints;
  std::vector<std::vector<double>> kept_doubles;
  std::vector<std::vector<int32_t>> kept_ints;

  void detach() {
    if (!owner) return;
    for (auto* v : doubles) {
      kept_doubles.push_back(std::move(*v));
      *v = kept_doubles.back();
    }
    for (auto* v : ints) {
      kept_ints.push_back(std::move(*v));
      *v = kept_ints.back();
    }
    owner.reset();
  }
};

void Simulation::detach_views() {
  for (const auto& w : pins)
    if (auto p = w.lock()) p->detach();
  pins.clear();
}

void Simulation::check_idle() const {
  if (stepping) throw std::runtime_error("the simulation is stepping in another thread; wait for it to return");
}

namespace {

template <class T>
py::array read_only_view(const std::vector<T>& v, const std::shared_ptr<ViewPin>& pin) {
  const py::capsule base(new std::shared_ptr<ViewPin>(pin),
                         [](void* p) { delete static_cast<std::shared_ptr<ViewPin>*>(p); });
  py::array a(py::dtype::of<T>(), {static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))},
              v.data(), base);
  a.attr("flags").attr("writeable") = false;
  return a;
}

using Named = std::vector<std::pair<const char*, std::vector<double>*>>;
using NamedInts = std::vector<std::pair<const char*, std::vector<int32_t>*>>;

py::dict views(const std::shared_ptr<Simulation>& s, const Named& doubles, const NamedInts& ints) {
  s->check_idle();
  auto pin = std::make_shared<ViewPin>();
  pin->owner = s;
  s->pins.push_back(pin);
  py::dict d;
  for (const auto& [name, v] : doubles) {
    pin->doubles.push_back(v);
    d[name] = read_only_view(*v, pin);
  }
  for (const auto& [name, v] : ints) {
    pin->ints.push_back(v);
    d[name] = read_only_view(*v, pin);
  }
  return d;
}

template <class T>
py::array copy_of(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

}  // namespace

py::dict host_views(const std::shared_ptr<Simulation>& s) {
  Hosts& h = s->core->state().world.hosts;
  py::dict d = views(s, {{"x", &h.x}, {"y", &h.y}, {"angle", &h.angle}, {"vx", &h.vx}, {"vy", &h.vy}, {"omega", &h.omega}},
                     {{"id", &h.id}, {"layer", &h.layer}, {"shape", &h.shape}});
  // the species of each host's shape: a copy, as no array holds it per host
  const std::vector<HostShape>& shapes = s->core->state().world.shapes;
  std::vector<int32_t> species(h.size());
  for (size_t i = 0; i < h.size(); ++i) species[i] = shapes[static_cast<size_t>(h.shape[i])].species;
  py::array a = copy_of(species);
  a.attr("flags").attr("writeable") = false;
  d["species"] = a;
  return d;
}

py::dict subsphere_views(const std::shared_ptr<Simulation>& s) {
  SubSpheres& b = s->core->state().world.subs;
  return views(s, {{"x", &b.x}, {"y", &b.y}, {"vx", &b.vx}, {"vy", &b.vy}, {"radius", &b.radius}},
               {{"host", &b.host}});
}

namespace {

// A touching pair's geometry: the unit normal from i towards j, the contact point, the
// overlap and the number of contact points (1 for two sub-spheres).
struct PairGeometry {
  Vec2 normal, point;
  double overlap = 0.0;
  int points = 0;
};

PairGeometry subsphere_pair(const SubSpheres& b, size_t i, size_t j) {
  const Vec2 d{b.x[j] - b.x[i], b.y[j] - b.y[i]};
  const Vec2 n = d * (1.0 / norm(d));
  const double delta = b.radius[i] + b.radius[j] - norm(d);
  return {n, Vec2{b.x[i], b.y[i]} + n * (b.radius[i] - 0.5 * delta), delta, 1};
}

// Hosts hi and hj's cores collided as the contact stage does (A the host of the smaller id):
// the mean of the points of all the pair's manifolds (one, or one per touching piece pair of a
// concave host), the deepest overlap and the normal of the manifold that has it.
PairGeometry core_pair(const ContactStage& st, size_t hi, size_t hj) {
  const Hosts& h = st.world.hosts;
  const bool i_is_a = h.id[hi] < h.id[hj];
  std::vector<PieceManifold> found;
  const int points = host_manifolds(st.stepper.cores, i_is_a ? hi : hj, i_is_a ? hj : hi, found);
  PairGeometry g{{}, {}, -1.0, points};
  for (const PieceManifold& f : found)
    for (int q = 0; q < f.m.count; ++q) {
      g.point += f.m.points[q].point * (1.0 / points);
      if (f.m.points[q].overlap > g.overlap)  // the manifold's normal points from B to A
        g.overlap = f.m.points[q].overlap, g.normal = i_is_a ? f.m.normal * -1.0 : f.m.normal;
    }
  return g;
}

}  // namespace

py::dict contacts(Simulation& s) {
  s.check_idle();
  const bool cores = s.core->resolved().def.particles.representation == Representation::spheropolygon;
  const ContactStage stage = contact_stage_now(s.core->state().world, s.core->state().stepper);
  const PairForces& pf = stage.stepper.pair_forces;
  const SubSpheres& b = stage.world.subs;
  std::vector<int32_t> i_sub, j_sub, i_host, j_host, points;
  std::vector<double> fn, ft, fx, fy, px, py_, overlap;
  for (const TouchingPair& p : touching_pairs(stage.stepper.list, pf)) {
    const size_t i = static_cast<size_t>(p.i), j = static_cast<size_t>(p.j), k = static_cast<size_t>(p.slot);
    const PairGeometry g = cores ? core_pair(stage, static_cast<size_t>(b.host[i]), static_cast<size_t>(b.host[j]))
                                 : subsphere_pair(b, i, j);
    if (g.points == 0) continue;
    const Vec2 f{pf.fx[k], pf.fy[k]};  // on j
    i_sub.push_back(p.i);
    j_sub.push_back(p.j);
    i_host.push_back(b.host[i]);
    j_host.push_back(b.host[j]);
    fx.push_back(f.x);
    fy.push_back(f.y);
    fn.push_back(dot(f, g.normal));
    ft.push_back(cross(g.normal, f));
    px.push_back(g.point.x);
    py_.push_back(g.point.y);
    overlap.push_back(g.overlap);
    points.push_back(g.points);
  }
  py::dict out;
  out["i"] = copy_of(i_sub);
  out["j"] = copy_of(j_sub);
  out["host_i"] = copy_of(i_host);
  out["host_j"] = copy_of(j_host);
  out["normal_force"] = copy_of(fn);
  out["tangential_force"] = copy_of(ft);
  out["fx"] = copy_of(fx);
  out["fy"] = copy_of(fy);
  out["px"] = copy_of(px);
  out["py"] = copy_of(py_);
  out["overlap"] = copy_of(overlap);
  out["points"] = copy_of(points);
  return out;
}

}  // namespace sipdem::python
