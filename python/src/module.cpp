// sipdem._sipdem: the Python binding of the library. Cases load and validate as in the
// command line; a simulation steps with the GIL released and shows its arrays to NumPy
// as read-only views into the structure-of-arrays storage (views.hpp). The Python
// package (python/sipdem/) builds the public API on top of this.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>

#include "sim_core.hpp"
#include "sipdem/io/checkpoint.hpp"
#include "views.hpp"

namespace py = pybind11;
using namespace sipdem;
using sipdem::python::SimCore;
using sipdem::python::Simulation;

namespace {

// Steps between two looks for a pending KeyboardInterrupt: the GIL is taken once per chunk.
constexpr int64_t steps_per_chunk = 1000;

py::object json_value(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

py::tuple case_result(const LoadedCase& lc) {
  py::list errors;
  for (const CaseError& e : lc.errors) errors.append(py::make_tuple(e.where, e.key, e.message, e.text()));
  if (!lc.ok()) return py::make_tuple(py::none(), errors);
  return py::make_tuple(py::cast(lc.resolved), errors);
}

// Runs the steps with the GIL released, in chunks, taking it between them to let a
// KeyboardInterrupt through (the state stays whole: advance_run ends on a whole step).
void advance(Simulation& sim, int64_t n) {
  sim.check_idle();
  sim.detach_views();
  while (n > 0 && !sim.core->state().done) {
    const int64_t chunk = std::min(n, steps_per_chunk);
    sim.stepping = true;
    try {
      const py::gil_scoped_release unlocked;
      sim.core->advance(chunk);
    } catch (...) {
      sim.stepping = false;
      throw;
    }
    sim.stepping = false;
    n -= chunk;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
}

py::dict series_columns(const std::vector<SeriesRow>& rows) {
  auto column = [&](auto field) {
    using T = std::decay_t<decltype(rows[0].*field)>;
    py::array_t<T> a(static_cast<py::ssize_t>(rows.size()));
    auto m = a.mutable_unchecked();
    for (size_t k = 0; k < rows.size(); ++k) m(static_cast<py::ssize_t>(k)) = rows[k].*field;
    return a;
  };
  py::list phase;
  for (const SeriesRow& r : rows) phase.append(to_string(r.phase));
  py::dict d;
  d["t"] = column(&SeriesRow::t);
  d["phase"] = phase;
  d["kinetic_energy"] = column(&SeriesRow::kinetic_energy);
  d["contacts"] = column(&SeriesRow::contacts);
  d["wall_contacts"] = column(&SeriesRow::wall_contacts);
  d["max_overlap_over_ds"] = column(&SeriesRow::max_overlap_ds);
  d["voidage"] = column(&SeriesRow::voidage);
  d["in_bed"] = column(&SeriesRow::in_bed);
  d["discharged"] = column(&SeriesRow::discharged);
  d["max_dzeta_over_ds"] = column(&SeriesRow::max_dzeta_ds);
  d["mean_dzeta_over_ds"] = column(&SeriesRow::mean_dzeta_ds);
  d["orifice_voidage"] = column(&SeriesRow::orifice_voidage);
  d["envelope_voidage"] = column(&SeriesRow::envelope_voidage);
  d["envelope_orifice_voidage"] = column(&SeriesRow::envelope_orifice_voidage);
  d["reinserted"] = column(&SeriesRow::reinserted);
  return d;
}

py::dict discharge_columns(const std::vector<ExitEvent>& rows) {
  py::array_t<double> t(static_cast<py::ssize_t>(rows.size())), mass(t.size()), fraction(t.size());
  py::array_t<int> count(t.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    const auto i = static_cast<py::ssize_t>(k);
    t.mutable_at(i) = rows[k].t;
    count.mutable_at(i) = rows[k].discharged;
    mass.mutable_at(i) = rows[k].mass;
    fraction.mutable_at(i) = rows[k].fraction;
  }
  py::dict d;
  d["t"] = t;
  d["discharged"] = count;
  d["discharged_mass"] = mass;
  d["fraction"] = fraction;
  return d;
}

std::unique_ptr<SimCore> make_core(const ResolvedCase& c, const std::string& dir, bool force, int threads) {
  const py::gil_scoped_release unlocked;  // pouring the charge takes a while for big cases
  return std::make_unique<SimCore>(c, dir, force, threads);
}

}  // namespace

PYBIND11_MODULE(_sipdem, m) {
  m.doc() = "sipdem's C++ library; use the sipdem package";
  m.attr("cli_path") = SIPDEM_CLI;  // the program this module was built with
  py::register_exception<OutputError>(m, "OutputError", PyExc_OSError);
  py::register_exception<NumericalFailure>(m, "NumericalFailure", PyExc_RuntimeError);
  py::register_exception<DecodeError>(m, "DecodeError", PyExc_ValueError);

  py::class_<ResolvedCase>(m, "ResolvedCase")
      .def("describe", [](const ResolvedCase& r) { return describe_resolved(r); })
      .def("inputs", [](const ResolvedCase& r) { return json_value(resolved_inputs_json(r)); })
      .def_property_readonly("fingerprint", [](const ResolvedCase& r) { return case_fingerprint(r); })
      .def_readonly("dt", &ResolvedCase::dt)
      .def_readonly("dt_reason", &ResolvedCase::dt_reason)
      .def_readonly("skin_reason", &ResolvedCase::skin_reason)
      .def_readonly("k_c", &ResolvedCase::k_c)
      .def_readonly("k_c_reason", &ResolvedCase::k_c_reason)
      .def_readonly("k_r_reason", &ResolvedCase::k_r_reason)
      .def_readonly("eta_r_reason", &ResolvedCase::eta_r_reason)
      .def_readonly("zeta", &ResolvedCase::zeta)
      .def_readonly("mass", &ResolvedCase::mass)
      .def_readonly("inertia", &ResolvedCase::inertia)
      .def_readonly("bed_height", &ResolvedCase::bed_height)
      .def_property_readonly("end_time", [](const ResolvedCase& r) { return r.def.simulation.end_time; })
      .def_property_readonly("representation",
                             [](const ResolvedCase& r) { return to_string(r.def.particles.representation); })
      .def_property_readonly("dt_limits", [](const ResolvedCase& r) {
        return json_value(summary_json(r, RunResult{}, RunInfo{})["dt_limits"]);
      });

  m.def("load_case", [](const std::string& path, const std::vector<std::string>& sets) {
    return case_result(load_case(path, sets));
  });
  m.def("parse_case", [](const std::string& text, const std::string& source, const std::vector<std::string>& sets) {
    return case_result(parse_case(text, source, sets));
  });

  py::class_<Simulation, std::shared_ptr<Simulation>>(m, "Simulation")
      .def(py::init([](const ResolvedCase& c, const std::string& dir, bool force, int threads) {
             return std::make_shared<Simulation>(make_core(c, dir, force, threads));
           }),
           py::arg("case"), py::arg("dir"), py::arg("force"), py::arg("threads"))
      .def_static("resume",
                  [](const ResolvedCase& c, const std::string& dir, int threads) {
                    return std::make_shared<Simulation>(SimCore::resume(c, dir, threads));
                  })
      .def("advance", [](Simulation& s, int64_t n) { advance(s, n); })
      .def("advance_to", [](Simulation& s, double t) { advance(s, s.core->steps_to(t)); })
      .def("steps_to", [](Simulation& s, double t) { return s.core->steps_to(t); })
      .def_property_readonly("time", [](Simulation& s) { return s.core->state().world.time; })
      .def_property_readonly("phase", [](Simulation& s) { return to_string(s.core->state().phase); })
      .def_property_readonly("steps", [](Simulation& s) { return s.core->state().result.steps; })
      .def_property_readonly("done", [](Simulation& s) { return s.core->state().done; })
      .def_property_readonly("stop_reason", [](Simulation& s) { return s.core->state().result.stop_reason; })
      .def_property_readonly("t_open", [](Simulation& s) { return s.core->state().result.t_open; })
      .def_property_readonly("threads", [](Simulation& s) { return s.core->threads(); })
      .def_property_readonly("dir", [](Simulation& s) { return s.core->dir(); })
      .def_property_readonly("dt", [](Simulation& s) { return s.core->resolved().dt; })
      .def_property_readonly("end_time", [](Simulation& s) { return s.core->resolved().def.simulation.end_time; })
      .def_property_readonly("inserted", [](Simulation& s) { return s.core->state().result.inserted; })
      .def_property_readonly("discharged", [](Simulation& s) { return s.core->state().result.discharged; })
      .def_property_readonly("fingerprint", [](Simulation& s) { return s.core->state().result.fingerprint; })
      .def("hosts", [](const std::shared_ptr<Simulation>& s) { return python::host_views(s); })
      .def("subspheres", [](const std::shared_ptr<Simulation>& s) { return python::subsphere_views(s); })
      .def("contacts", [](Simulation& s) { return python::contacts(s); })
      .def("series", [](Simulation& s) { return series_columns(s.core->series()); })
      .def("discharge", [](Simulation& s) { return discharge_columns(s.core->exits()); })
      .def("summary", [](Simulation& s) { return json_value(s.core->summary()); })
      .def("checkpoint",
           [](Simulation& s, const std::string& dir) {
             s.check_idle();
             return s.core->checkpoint(dir);
           })
      .def("render", [](Simulation& s, const std::string& colour) {
        s.check_idle();
        const std::string png = s.core->render(colouring_named(colour));
        return py::bytes(png);
      });
}
