#pragma once
// granular_rods.Simulation: the giraffe host's run of a case (coupling::CoupledSimulation; psy
// alone when the case has no rods), driven by the executables' own time loop
// (io::TimeLoop): the same frames, checkpoints, energy guard and result file.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "case.hpp"
#include "coupling/coupled_simulation.hpp"
#include "io/run_loop.hpp"
#include "io/time_loop.hpp"

namespace granular_rods {

class Simulation {
 public:
  // output: the result file's path (nothing: no file). threads: OpenMP threads (nothing: the
  // executables' automatic choice). restart: continue `output` from its newest checkpoint.
  Simulation(const Case& c, const std::optional<std::string>& output, std::optional<int> threads,
             bool quiet, bool restart = false);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Steps until time `until` (nothing: the case's /time/end), or n steps; `self` is the Python
  // object, given to the on_step callbacks. Both release the GIL while the solvers run.
  void run(std::optional<double> until, const py::object& self);
  void step(long n, const py::object& self);
  // Ends the run (a checkpoint of the state reached, status "interrupted" unless at its end).
  void close();
  void on_step(py::function callback, long every);

  const coupling::CoupledSimulation& host() const { return *host_; }
  const io::RunDef& run_def() const { return prepared_.run; }
  bool is_open() const { return loop_ != nullptr; }
  const std::string& status() const { return status_; }
  const std::optional<std::string>& output() const { return output_; }
  int threads() const { return threads_; }
  // The stability report's lines (io::print_step_report), as printed before the first step.
  const std::vector<std::string>& stability() const { return stability_; }
  py::dict energy() const;

  // The grains in id order (empty without grains) as of the last step the Python side saw
  // (psy::World::snapshot_particles): sim.grains' views, rewritten in place.
  const psy::ParticleStore& grain_state() const { return grains_; }
  // The writable (N, 3) array of forces on the grains [N] (CoupledSimulation::set_applied_forces),
  // made on first use from those the state holds.
  std::vector<Eigen::Vector3d>& external_force();
  // Rod nodes in the case's numbering, gathered from giraffe's models at the current step.
  struct RodState {
    std::vector<Eigen::Vector3d> position, velocity, rotation;
    long generation = -1;
  };
  const RodState& rod_state();

 private:
  struct Callback {
    py::function call;
    long every = 1;
  };
  template <class KeepGoing>
  void drive(KeepGoing keep_going, double stop, const py::object& self);
  bool call_back(const py::object& self);  // false: a callback asked to stop
  void end_run(io::RunEnd end);
  void refresh_grains();  // grains_ from psy
  void require_open() const;

  io::Document document_;
  std::optional<std::string> output_;
  io::PreparedRun prepared_;
  coupling::CoupledSimulation* host_ = nullptr;  // prepared_.sim
  io::OpenedResult opened_;
  std::unique_ptr<io::TimeLoop> loop_;      // null once the run has ended
  std::string status_ = "running";
  std::vector<std::string> stability_;
  std::vector<Callback> callbacks_;
  std::vector<Eigen::Vector3d> external_force_;
  bool external_force_used_ = false;
  long generation_ = 0;  // bumped by every step
  int threads_ = 1;      // OpenMP threads of this run's steps
  RodState rods_;
  psy::ParticleStore grains_;
};

}  // namespace granular_rods
