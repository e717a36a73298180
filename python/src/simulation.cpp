#include "simulation.hpp"

#include <iostream>
#include <sstream>

#include <omp.h>

#include "coupling/simulation.hpp"
#include "io/output_target.hpp"
#include "io/step_report.hpp"

namespace granular_rods {

namespace {

using io::RunEnd;

// Wall time between two looks at Python's signal flags (Ctrl-C) during run() [s].
constexpr double kSignalCheckSeconds = 0.05;

// The JSON pointer a solver's message opens with (coupling/simulation.hpp), else "".
std::string leading_pointer(const std::string& message) {
  if (message.empty() || message.front() != '/') return {};
  return message.substr(0, message.find_first_of(": "));
}

}  // namespace

Simulation::Simulation(const Case& c, const std::optional<std::string>& output, std::optional<int> threads,
                       bool quiet, bool restart)
    : document_(c.document()), output_(output) {
  if (threads) {
    if (*threads < 1) throw py::value_error("threads: at least 1");
    omp_set_num_threads(*threads);
  }
  io::RunDef run = io::read_run(document_.root(), c.file);
  run.output_file = output.value_or("");  // none: no result file, no checkpoints
  if (output && !restart) io::check_output_target(*output);  // before any set-up
  const io::SimulationFactory factory = [this](io::CaseInput& in) -> std::unique_ptr<io::Simulation> {
    std::unique_ptr<coupling::CoupledSimulation> sim = coupling::make_host_simulation(in);
    host_ = sim.get();
    return sim;
  };
  try {
    prepared_ = io::prepare_run(document_, run, quiet, false, factory);
  } catch (const std::invalid_argument& e) {
    raise_case_error(io::definition_error(c.file, e), leading_pointer(e.what()), c.file);
  }
  if (!quiet) {
    for (const std::string& w : prepared_.warnings) std::cerr << "granular_rods: warning: " << w << "\n";
    for (const std::string& n : prepared_.notes) std::cerr << "granular_rods: " << n << "\n";
  }
  io::Simulation& sim = *prepared_.sim;
  if (output) opened_ = io::open_result(sim, prepared_.run, document_, c.file, restart);
  const auto choice = io::choose_threads(sim, threads.value_or(0));
  if (choice && !quiet)
    std::cerr << "granular_rods: threads: " << choice->threads << " (auto: " << choice->reason << ")\n";
  threads_ = omp_get_max_threads();
  loop_ = std::make_unique<io::TimeLoop>(sim, prepared_.run, opened_.file.get(), quiet,
                                              opened_.resume ? &*opened_.resume : nullptr, !quiet);
  std::ostringstream report;
  io::print_step_report(report, loop_->limits(), loop_->guard());
  std::istringstream lines(report.str());
  for (std::string line; std::getline(lines, line);) stability_.push_back(line);
  try {
    loop_->begin();
  } catch (const io::RunFailure&) {
    end_run(RunEnd::stopped);
    throw;
  }
  refresh_grains();
}

Simulation::~Simulation() {
  try {
    close();
  } catch (const std::exception& e) {
    std::cerr << "granular_rods: closing the run: " << e.what() << "\n";
  }
}

void Simulation::require_open() const {
  if (loop_) return;
  throw std::logic_error("the run has ended (" + status_ + ", t = " + std::to_string(host_->time()) +
                         " s); continue it with Simulation.restart(output, set={\"/time/end\": ...})");
}

void Simulation::run(std::optional<double> until, const py::object& self) {
  require_open();
  const double end = prepared_.run.end, stop = until.value_or(end);
  if (stop > end + 0.5 * host_->dt())
    throw py::value_error("until = " + std::to_string(stop) + " s is past the run's end, /time/end = " +
                          std::to_string(end) + " s");
  drive([&] { return !loop_->done() && host_->time() < stop - 0.5 * host_->dt(); }, stop, self);
}

void Simulation::step(long n, const py::object& self) {
  require_open();
  if (n < 1) throw py::value_error("step(n): n is at least 1");
  const long last = host_->steps() + n;
  drive([&] { return !loop_->done() && host_->steps() < last; }, prepared_.run.end, self);
}

template <class KeepGoing>
void Simulation::drive(KeepGoing keep_going, double stop, const py::object& self) {
  using Clock = std::chrono::steady_clock;
  omp_set_num_threads(threads_);  // this run's, whatever another simulation set since
  bool interrupted = false;
  try {
    py::gil_scoped_release nogil;
    Clock::time_point looked = Clock::now();
    while (keep_going()) {
      if (external_force_used_) host_->set_applied_forces(external_force_);
      loop_->step(stop);
      ++generation_;
      bool due = false;
      for (const Callback& c : callbacks_) due = due || host_->steps() % c.every == 0;
      const bool look = std::chrono::duration<double>(Clock::now() - looked).count() > kSignalCheckSeconds;
      if (!due && !look) continue;
      py::gil_scoped_acquire gil;
      if (look) {
        looked = Clock::now();
        if (PyErr_CheckSignals() != 0) {  // KeyboardInterrupt (or another handler's error) is set
          interrupted = true;
          break;
        }
      }
      if (due && !call_back(self)) break;
    }
  } catch (const io::RunFailure&) {
    refresh_grains();
    end_run(RunEnd::stopped);
    throw;
  } catch (py::error_already_set& e) {  // from a callback: Ctrl-C may land in its Python code
    refresh_grains();
    if (e.matches(PyExc_KeyboardInterrupt)) end_run(RunEnd::interrupted);
    throw;
  }
  refresh_grains();
  if (interrupted) {
    end_run(RunEnd::interrupted);
    throw py::error_already_set();
  }
  if (loop_->done()) end_run(RunEnd::completed);
}

bool Simulation::call_back(const py::object& self) {
  refresh_grains();
  bool go_on = true;
  for (const Callback& c : callbacks_)
    if (host_->steps() % c.every == 0) {
      const py::object answer = c.call(self);
      go_on = go_on && !(py::isinstance<py::bool_>(answer) && !answer.cast<bool>());
    }
  return go_on;
}

void Simulation::refresh_grains() {
  if (host_->world()) host_->world()->snapshot_particles(grains_);
}

void Simulation::on_step(py::function callback, long every) {
  if (every < 1) throw py::value_error("on_step(callback, every): every is at least 1");
  callbacks_.push_back({std::move(callback), every});
}

void Simulation::end_run(RunEnd end) {
  std::unique_ptr<io::TimeLoop> loop = std::move(loop_);
  status_ = end == RunEnd::completed ? "completed" : end == RunEnd::stopped ? "stopped" : "interrupted";
  loop->finish(end);
  opened_.file.reset();  // closed, its lock released
}

void Simulation::close() {
  if (loop_) end_run(loop_->done() ? RunEnd::completed : RunEnd::interrupted);
}

py::dict Simulation::energy() const {
  const coupling::SystemEnergy e = host_->energy();
  py::dict d;
  const std::string prefix = "energy/";
  for (const auto& [name, value] : coupling::energy_series(e)) d[py::str(std::string(name).substr(prefix.size()))] = value;
  d["grain_applied_work"] = e.grain_applied_work;
  return d;
}

std::vector<Eigen::Vector3d>& Simulation::external_force() {
  if (!host_->world()) throw std::logic_error("external_force: the case has no grains");
  if (!external_force_used_) {
    external_force_ = host_->applied_forces();  // those of a checkpoint continued from
    external_force_.resize(host_->world()->particles_as_stored().size(), Eigen::Vector3d::Zero());
    external_force_used_ = true;
  }
  return external_force_;
}

const Simulation::RodState& Simulation::rod_state() {
  if (rods_.generation == generation_) return rods_;
  const auto n = static_cast<std::size_t>(host_->rod_node_count());
  rods_.position.resize(n), rods_.velocity.resize(n), rods_.rotation.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    rods_.position[k] = host_->rod_position(static_cast<int>(k));
    rods_.velocity[k] = host_->rod_velocity(static_cast<int>(k));
    rods_.rotation[k] = host_->rod_rotation(static_cast<int>(k));
  }
  rods_.generation = generation_;
  return rods_;
}

}  // namespace granular_rods
