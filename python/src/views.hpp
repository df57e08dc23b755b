#pragma once
// NumPy views of a simulation's arrays without a copy. Each view's base object holds a
// pin, and the pin holds the simulation, so a view never outlives the memory it shows.
// Before the simulation next changes its state it detaches the live pins: each takes
// the vectors it shows (moving a std::vector keeps its storage) and the world continues
// on copies, so a view keeps showing the state it was taken at.
#include <memory>
#include <vector>

#include <pybind11/pybind11.h>

#include "sim_core.hpp"

namespace sipdem::python {

struct ViewPin;

struct Simulation {
  explicit Simulation(std::unique_ptr<SimCore> c) : core(std::move(c)) {}
  std::unique_ptr<SimCore> core;
  std::vector<std::weak_ptr<ViewPin>> pins;
  bool stepping = false;  // steps run without the GIL: another Python thread must wait
  // Called before every change of the state.
  void detach_views();
  // Throws RuntimeError while another thread steps this simulation.
  void check_idle() const;
};

// x, y, angle, vx, vy, omega (float64), id, layer, species (int32): one entry per host.
pybind11::dict host_views(const std::shared_ptr<Simulation>& s);
// x, y, vx, vy, radius (float64), host (int32, the host's index in the host arrays).
pybind11::dict subsphere_views(const std::shared_ptr<Simulation>& s);
// The touching sub-sphere pairs with their forces and contact points (copies).
pybind11::dict contacts(Simulation& s);

}  // namespace sipdem::python
