#include "views.hpp"

#include <cmath>
#include <stdexcept>

#include <pybind11/numpy.h>

#include "sipdem/integrate/stepper.hpp"
#include "sipdem/measure/contact_network.hpp"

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
  return views(s, {{"x", &h.x}, {"y", &h.y}, {"angle", &h.angle}, {"vx", &h.vx}, {"vy", &h.vy}, {"omega", &h.omega}},
               {{"id", &h.id}, {"layer", &h.layer}, {"species", &h.shape}});
}

py::dict subsphere_views(const std::shared_ptr<Simulation>& s) {
  SubSpheres& b = s->core->state().world.subs;
  return views(s, {{"x", &b.x}, {"y", &b.y}, {"vx", &b.vx}, {"vy", &b.vy}, {"radius", &b.radius}},
               {{"host", &b.host}});
}

py::dict contacts(Simulation& s) {
  s.check_idle();
  const ResolvedCase& c = s.core->resolved();
  if (c.def.particles.representation == Representation::spheropolygon)
    throw py::value_error("contacts(): the spheropolygon representation has no sub-sphere pairs; its contacts are "
                          "between cores");
  const ContactStage stage = contact_stage_now(s.core->state().world, s.core->state().stepper);
  const PairForces& pf = stage.stepper.pair_forces;
  const SubSpheres& b = stage.world.subs;
  std::vector<int32_t> i_sub, j_sub, i_host, j_host;
  std::vector<double> fn, ft, fx, fy, px, py_, overlap;
  for (const TouchingPair& p : touching_pairs(stage.stepper.list, pf)) {
    const size_t i = static_cast<size_t>(p.i), j = static_cast<size_t>(p.j), k = static_cast<size_t>(p.slot);
    const double dx = b.x[j] - b.x[i], dy = b.y[j] - b.y[i], d = std::hypot(dx, dy);
    const double nx = dx / d, ny = dy / d, delta = b.radius[i] + b.radius[j] - d;
    const double gx = pf.fx[k], gy = pf.fy[k];  // on j
    i_sub.push_back(p.i);
    j_sub.push_back(p.j);
    i_host.push_back(b.host[i]);
    j_host.push_back(b.host[j]);
    fx.push_back(gx);
    fy.push_back(gy);
    fn.push_back(gx * nx + gy * ny);
    ft.push_back(-gx * ny + gy * nx);
    px.push_back(b.x[i] + nx * (b.radius[i] - 0.5 * delta));
    py_.push_back(b.y[i] + ny * (b.radius[i] - 0.5 * delta));
    overlap.push_back(delta);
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
  return out;
}

}  // namespace sipdem::python
