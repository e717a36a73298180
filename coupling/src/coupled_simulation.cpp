#include "coupling/coupled_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "coupling/grain_rod_contribution.hpp"
#include "coupling/grain_rod_surface_contribution.hpp"
#include "coupling/stability_report.hpp"
#include "giraffe/partition.hpp"
#include "coupling/thread_choice.hpp"
#include "io/grain_health.hpp"

namespace coupling {

namespace {

// Share of the node search margin kept for a node that is at rest at the start of a step: the
// contact that starts during the step moves it by a small fraction of its radius [-].
constexpr double kRestMargin = 0.05;

// Adds the wall time of its scope to `total` [s] (CouplingStats).
class ScopedSeconds {
 public:
  explicit ScopedSeconds(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopedSeconds() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  ScopedSeconds(const ScopedSeconds&) = delete;
  ScopedSeconds& operator=(const ScopedSeconds&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

// Adds the process CPU time of its scope to `total` [s].
class ScopedCpuSeconds {
 public:
  explicit ScopedCpuSeconds(double& total) : total_(total), start_(std::clock()) {}
  ~ScopedCpuSeconds() { total_ += static_cast<double>(std::clock() - start_) / CLOCKS_PER_SEC; }
  ScopedCpuSeconds(const ScopedCpuSeconds&) = delete;
  ScopedCpuSeconds& operator=(const ScopedCpuSeconds&) = delete;

 private:
  double& total_;
  std::clock_t start_;
};

}  // namespace

void CoupledSimulation::count_rod_step(const giraffe::StepStatus& st) {
  ++stats_.group_solves;
  stats_.newton_iterations += st.iterations;
  stats_.factorizations += st.factorizations;
  stats_.rigid_steps += st.rigid_steps;
  stats_.rod_assembly_seconds += st.assembly_seconds;
  stats_.rod_linear_seconds += st.factor_seconds;
  stats_.components_solved += st.solved_components;
  stats_.components_skipped += st.skipped_components;
  stats_.cuts += st.cuts;
  stats_.full_newton_retries += st.full_newton_retries;
  if (!st.notice.empty() && !quiet_) std::cerr << st.notice;  // a linear rod past its linear_limit
}

void GrainLoads::assign_zero(std::size_t grains) {
  force.assign(grains, Eigen::Vector3d::Zero());
  moment.assign(grains, Eigen::Vector3d::Zero());
}

void GrainLoads::set_zero() {
  std::fill(force.begin(), force.end(), Eigen::Vector3d::Zero());
  std::fill(moment.begin(), moment.end(), Eigen::Vector3d::Zero());
}

CoupledSimulation::CoupledSimulation(const ResolvedCase& setup, bool quiet)
    : def_(setup.def), law_(setup.law),
      geometry_(setup.def.grain_rod ? setup.def.grain_rod->geometry : GrainRodGeometry::surface), dt_(setup.dt),
      dem_substeps_(setup.def.stepping.dem_substeps), fem_substeps_(setup.def.stepping.fem_substeps),
      quiet_(quiet) {
  if (setup.grains) {
    world_ = std::make_unique<psy::World>(*setup.grains);
    world_->keep_step_sums(true);  // the health check's and the guard's sums, in the step's pass
    if (!quiet) std::cerr << "psy: " << world_->skin_reason() << "\npsy: " << world_->sleep_thresholds().reason << "\n";
    world_->snapshot_field(&psy::ParticleStore::radius, grain_radius_);
    world_->snapshot_field(&psy::ParticleStore::inv_mass, grain_inv_mass_);
    for (GrainLoads* l : {&current_, &next_, &previous_, &substep_, &applied_}) l->assign_zero(grain_radius_.size());
    for (double r : grain_radius_) grain_radius_max_ = std::max(grain_radius_max_, r);
    initial_grain_potential_ = world_->potential_energy();
  }
  if (def_.has_rods && !def_.rods.rods.empty()) build_rods(def_.rods);
  static_ = def_.rods.solver.analysis == giraffe::Analysis::static_analysis && !groups_.empty();
  if (static_ && world_ && !grain_radius_.empty())
    throw std::runtime_error("a static rod analysis cannot hold grains: use \"analysis\": \"dynamic\"");
  HostSteps host{.dt = dt_, .world = world_.get(), .rod_groups = group_count(),
                 .rod_transit = std::numeric_limits<double>::infinity()};
  for (const Group& g : groups_) host.rod_transit = std::min(host.rod_transit, g.model->axial_transit_time());
  limits_ = coupled_step_limits(setup, host);  // judges dt_, the largest step the controller takes
  if (def_.stepping.tolerance > 0.0 && !static_) start_step_control();
}

CoupledSimulation::~CoupledSimulation() = default;

void CoupledSimulation::build_rods(const giraffe::ModelDef& rods) {
  giraffe::RodPartition partition = giraffe::partition_rods(rods);
  for (giraffe::RodPartition::Part& part : partition.parts) {
    Group g;
    g.rods = part.rods;
    g.model = std::make_unique<giraffe::Model>(part.definition);
    g.radius.resize(static_cast<std::size_t>(g.model->node_count()));
    for (int n = 0; n < g.model->node_count(); ++n) {
      g.radius[static_cast<std::size_t>(n)] = g.model->contact_radius(n);
      node_radius_max_ = std::max(node_radius_max_, g.model->contact_radius(n));
    }
    g.time_invariant = !part.time_dependent;
    if (geometry_ == GrainRodGeometry::surface) g.elements = rod_elements(*g.model);
    groups_.push_back(std::move(g));
  }
  // Case numbering of nodes, elements and supports (rods in order).
  bool mixed = false;
  for (const giraffe::RodDef& r : rods.rods) mixed = mixed || r.element != rods.rods.front().element;
  for (std::size_t r = 0; r < rods.rods.size(); ++r) {
    const int first_case = static_cast<int>(node_map_.size());
    const giraffe::RodPartition::Place& place = partition.places[r];
    const Group& g = groups_[static_cast<std::size_t>(place.part)];
    const int count = g.model->rod_nodes(place.rod).count;
    for (int k = 0; k < count; ++k) node_map_.push_back({place.part, place.first_node + k});
    for (int e = 0; e < g.model->element_count(); ++e) {
      if (g.model->element_rod(e) != place.rod) continue;
      std::vector<int> nodes;
      for (int n : g.model->element_nodes(e)) nodes.push_back(first_case + n - place.first_node);
      if (mixed && nodes.size() == 3) {  // one XDMF topology: split into two segments
        elements_.push_back({nodes[0], nodes[1]});
        elements_.push_back({nodes[1], nodes[2]});
      } else {
        elements_.push_back(nodes);
      }
    }
    support_offset_.push_back(support_count_);
    for (const giraffe::SupportDef& s : rods.rods[r].supports)
      support_count_ += s.node == giraffe::kAllNodes ? count : 1;
  }
}

void CoupledSimulation::dem_substep(double theta) {
  // The reaction at the substep's end, extrapolated linearly from the last two FEM steps (the
  // rods are solved for the step's end only). A contact that has just started (no previous
  // reaction) holds its reaction; an extrapolation that would reverse it ends at zero.
  const auto extrapolate = [theta](const Eigen::Vector3d& now, const Eigen::Vector3d& before) {
    if (now.squaredNorm() == 0.0 || before.squaredNorm() == 0.0) return Eigen::Vector3d(now);
    const Eigen::Vector3d f = now + theta * (now - before);
    return f.dot(now) > 0.0 ? f : Eigen::Vector3d(Eigen::Vector3d::Zero());
  };
  for (std::size_t i = 0; i < current_.force.size(); ++i) {
    substep_.force[i] = extrapolate(current_.force[i], previous_.force[i]);
    substep_.moment[i] = extrapolate(current_.moment[i], previous_.moment[i]);
  }
  begin_dem_step();
  finish_dem_step(substep_);
}

void CoupledSimulation::begin_dem_step() {
  world_->snapshot_field(&psy::ParticleStore::position, x_before_);
  drag_power_before_ = drag_power();
  {
    const ScopedSeconds timer(stats_.dem_seconds);
    world_->begin_step();
  }
  world_->snapshot_field(&psy::ParticleStore::position, x_after_);
  world_->snapshot_field(&psy::ParticleStore::angular_velocity, omega_);  // omega_{n+1/2}
  const double h = world_->dt();
  rotation_.resize(omega_.size());
  for (std::size_t i = 0; i < omega_.size(); ++i) rotation_[i] = h * omega_[i];
}

void CoupledSimulation::finish_dem_step(const GrainLoads& loads) {
  {
    const ScopedSeconds timer(stats_.dem_seconds);
    world_->finish_step(loads.force, loads.moment);
  }
  drag_dissipated_ += 0.5 * world_->dt() * (drag_power_before_ + drag_power());
  // trapezoidal work of the grain-rod loads: applied_ at the step's start, loads at its end
  for (std::size_t i = 0; i < x_after_.size(); ++i)
    work_on_grains_ += 0.5 * (applied_.force[i] + loads.force[i]).dot(x_after_[i] - x_before_[i]) +
                       0.5 * (applied_.moment[i] + loads.moment[i]).dot(rotation_[i]);
  applied_ = loads;
  io::check_grains(*world_, steps_ + 1, time_ + dt_);  // psy's own run's check, of the host step
}

void CoupledSimulation::set_applied_forces(std::span<const Eigen::Vector3d> forces) {
  if (!world_) throw std::logic_error("coupling::CoupledSimulation::set_applied_forces: the case has no grains");
  world_->set_applied_forces(forces);
}

std::vector<Eigen::Vector3d> CoupledSimulation::applied_forces() const {
  return world_ ? world_->applied_forces() : std::vector<Eigen::Vector3d>{};
}

double CoupledSimulation::drag_power() {
  // Eq. (4): c_F |v - v_F|^2 summed over grains [W]; psy takes the drag trapezoidally (implicit
  // closing half-kick), so the trapezoidal rule on this power is its discrete dissipation.
  const double c = def_.scene.drag;
  if (c == 0.0) return 0.0;
  world_->snapshot_field(&psy::ParticleStore::velocity, velocity_);
  double P = 0.0;
  for (const Eigen::Vector3d& v : velocity_) P += c * (v - def_.scene.fluid_velocity).squaredNorm();
  return P;
}

void CoupledSimulation::advance() {
  const ScopedSeconds timer(stats_.step_seconds);
  const ScopedCpuSeconds cpu_timer(stats_.step_cpu_seconds);
  if (static_) {
    // Static rods (no grains): one load increment per step, so every increment is a frame; the
    // load factor stands in for the time.
    const int increments = def_.rods.solver.increments;
    const double factor = steps_ + 1 >= increments ? 1.0 : static_cast<double>(steps_ + 1) / increments;
    for (Group& g : groups_) {
      const ScopedSeconds rod_timer(stats_.rod_seconds);
      const giraffe::StepStatus st = g.model->solve_static_to(factor, nullptr);
      count_rod_step(st);
      if (!st.converged)
        throw io::RunFailure("static solution did not converge: " + st.message);
    }
    ++steps_;
    time_ = factor;
    return;
  }
  if (control_) {
    advance_adaptive();
    return;
  }
  const double t1 = static_cast<double>(steps_ + 1) * dt_;
  take_step(time_, t1);
  ++steps_;
  time_ = t1;
}

void CoupledSimulation::take_step(double t0, double t1) {
  const bool grains = !grain_radius_.empty();
  if (world_) {
    world_->snapshot_field(&psy::ParticleStore::position, x_start_);
    if (control_) {
      // as many psy steps as fit: the substeps follow the host step (step_control.hpp); the
      // extrapolation of the reactions runs over the previous host step
      const long n = std::max(1L, static_cast<long>(std::llround((t1 - t0) / world_->dt())));
      for (long k = 1; k < n; ++k)
        dem_substep(last_h_ > 0.0 ? static_cast<double>(k) * world_->dt() / last_h_ : 0.0);
    } else {
      for (int k = 1; k < dem_substeps_; ++k) dem_substep(static_cast<double>(k) / dem_substeps_);
    }
    begin_dem_step();
    x_end_ = x_after_;  // x(t1): psy's drift of its last (sub)step
  }
  if (!groups_.empty()) solve_rods(t0, t1, grains);
  if (world_) {
    finish_dem_step(next_);
    std::swap(previous_, current_);
    current_ = next_;
  }
}

void CoupledSimulation::solve_rods(double t0, double t1, bool with_grains) {
  next_.set_zero();
  double margin = 0.0;
  if (with_grains) {
    // Search margin [m]: half the grain travel over the step (grains are binned at mid-step)
    // plus what a rod node can move: twice its travel over the group's last solved step (before
    // any: twice the travel predicted from its velocity and acceleration), or a share of its
    // radius. Not the prediction in every step: the trapezoidal rule keeps the undamped
    // high-frequency modes of a stiff rod, whose nodal accelerations (and velocities) change sign
    // from step to step with little travel; on the shaken sieve screen |a| H^2 grew to decimetres
    // and the margin took in millions of grain-node pairs per step (5.6 M at t = 0.25 s).
    const double H = t1 - t0;
    double node_travel = 0.0;
    half_travel_ = 0.0;
    x_mid_.resize(x_start_.size());
    for (std::size_t i = 0; i < x_start_.size(); ++i) {
      x_mid_[i] = 0.5 * (x_start_[i] + x_end_[i]);
      half_travel_ = std::max(half_travel_, 0.5 * (x_end_[i] - x_start_[i]).norm());
    }
    for (const Group& g : groups_) {
      if (g.last_travel >= 0.0) {
        node_travel = std::max(node_travel, 2.0 * g.last_travel);
        continue;
      }
      for (int n = 0; n < g.model->node_count(); ++n)
        node_travel = std::max(node_travel, 2.0 * g.model->velocity(n).norm() * H +
                                                g.model->acceleration(n).norm() * H * H);
    }
    margin = half_travel_ + node_travel + kRestMargin * node_radius_max_;
    const ScopedSeconds timer(stats_.broad_phase_seconds);
    Eigen::AlignedBox3d sites;  // where the groups' sites ask from (solve_group)
    double site_radius_max = 0.0;
    for (Group& g : groups_) {
      g.scratch.resize(static_cast<std::size_t>(g.model->node_count()));
      for (int n = 0; n < g.model->node_count(); ++n) g.scratch[static_cast<std::size_t>(n)] = g.model->position(n);
      fill_sites(g, g.scratch);
      for (std::size_t k = 0; k < g.site_centre.size(); ++k) {
        sites.extend(g.site_centre[k]);
        site_radius_max = std::max(site_radius_max, g.site_radius[k]);
      }
    }
    broad_.bin(x_mid_, grain_radius_max_ + site_radius_max + margin, sites);
  }
  for (Group& g : groups_) solve_group(g, t0, t1, with_grains, margin);
}

void CoupledSimulation::solve_group(Group& g, double t0, double t1, bool with_grains,
                                    double margin) {
  giraffe::Model& model = *g.model;
  const auto nodes = static_cast<std::size_t>(model.node_count());
  find_candidates(g, with_grains, margin);
  if (group_rests(g, t1)) {
    ++stats_.group_skips;
    g.last_travel = 0.0;
    return;
  }
  // A skipped group is behind the host. Without loads or prescribed motions its equations do
  // not depend on time, so it goes on from its own clock; otherwise it catches up first (at
  // rest and unloaded until t0: that step is exact).
  if (!g.time_invariant && model.time() < t0 - 1e-9 * dt_) {
    const ScopedSeconds timer(stats_.rod_seconds);
    const giraffe::StepStatus st = model.step(t0 - model.time(), nullptr);
    count_rod_step(st);
    if (!st.converged) fail_group(g, t1, st);
  }
  const double m0 = model.time(), m1 = m0 + (t1 - t0);  // the step on the model's clock
  std::vector<Eigen::Vector3d> omega;
  if (law_.friction > 0.0 && !g.pairs.empty()) {
    omega.resize(nodes);
    for (std::size_t n = 0; n < nodes; ++n) omega[n] = model.angular_velocity(static_cast<int>(n));
  }
  GrainMotion motion;
  if (with_grains) motion = {m0, m1, x_start_, x_end_, omega_, grain_radius_};
  const bool surface = geometry_ == GrainRodGeometry::surface;
  std::optional<GrainRodContribution> on_nodes;
  std::optional<GrainRodSurfaceContribution> on_surface;
  if (surface) on_surface.emplace(law_, motion, g.elements, g.pairs, omega);
  else on_nodes.emplace(law_, motion, g.pairs, omega);
  giraffe::ExternalContribution* contribution =
      surface ? static_cast<giraffe::ExternalContribution*>(&*on_surface) : &*on_nodes;
  const double h = (t1 - t0) / fem_substeps_;
  for (int k = 0; k < fem_substeps_; ++k) {
    // The last substep lands exactly on t1.
    const double step = k + 1 == fem_substeps_ ? m1 - model.time() : h;
    giraffe::StepStatus st;
    {
      const ScopedSeconds timer(stats_.rod_seconds);
      st = model.step(step, g.pairs.empty() ? nullptr : contribution);
    }
    count_rod_step(st);
    if (!st.converged) fail_group(g, t1, st);
  }
  const auto responses = surface ? on_surface->responses() : on_nodes->responses();
  collect_reactions(g, responses, surface ? on_surface->points() : std::span<const CurvePoint>(), t1, with_grains);
  g.last_travel = 0.0;
  for (std::size_t n = 0; n < nodes; ++n)
    g.last_travel = std::max(g.last_travel, (model.position(static_cast<int>(n)) - g.scratch[n]).norm());
  if (with_grains) check_search_margin(g, margin, t1);
}

void CoupledSimulation::find_candidates(Group& g, bool with_grains, double margin) {
  const giraffe::Model& model = *g.model;
  const auto nodes = static_cast<std::size_t>(model.node_count());
  g.pairs.clear();
  if (!with_grains) {  // with grains, solve_rods gathered the positions for the broad phase
    g.scratch.resize(nodes);
    for (std::size_t n = 0; n < nodes; ++n) g.scratch[n] = model.position(static_cast<int>(n));
  }
  if (with_grains) {
    const ScopedSeconds timer(stats_.broad_phase_seconds);
    broad_.query(g.site_centre, g.site_radius, x_mid_, grain_radius_, margin, g.pairs);
    // an element's ball holds much more than its tube: keep the pairs within the margin of the
    // centreline itself (the node test of the broad phase is already this one)
    if (geometry_ == GrainRodGeometry::surface)
      std::erase_if(g.pairs, [&](const CandidatePair& c) { return !touches(g, c, g.scratch, x_mid_[c.grain], margin); });
  }
  stats_.candidate_pairs += static_cast<long>(g.pairs.size());
}

bool CoupledSimulation::group_rests(const Group& g, double t1) const {
  // A group at rest stays exactly at rest when no candidate touches its unmoved nodes at any
  // (sub)step end: its residual is zero at a zero increment. Such a group needs no solve.
  bool rest = true;
  for (std::size_t k = 0; rest && k < g.rods.size(); ++k)
    rest = g.model->rod_at_rest(static_cast<int>(k), t1 - g.model->time());
  for (std::size_t k = 0; rest && k < g.pairs.size(); ++k) {
    const CandidatePair& c = g.pairs[k];
    const Eigen::Vector3d& a = x_start_[c.grain];
    const Eigen::Vector3d& b = x_end_[c.grain];
    for (int j = 1; rest && j <= fem_substeps_; ++j)
      rest = !touches(g, c, g.scratch, a + (static_cast<double>(j) / fem_substeps_) * (b - a));
  }
  return rest;
}

void CoupledSimulation::fail_group(const Group& g, double t1, const giraffe::StepStatus& st) const {
  std::ostringstream msg;
  msg << "step " << steps_ + 1 << ", t = " << t1 << " s: rod group of rods";
  for (int r : g.rods) msg << " \"" << def_.rods.rods[static_cast<std::size_t>(r)].name << "\"";
  msg << " did not converge (" << g.pairs.size() << " grain-rod candidates): " << st.message;
  throw io::RunFailure(msg.str());
}

void CoupledSimulation::collect_reactions(const Group& g, std::span<const GrainRodResponse> responses,
                                          std::span<const CurvePoint> points, double t1, bool with_grains) {
  // f_str, m_str (Eq. 2-3) from the converged pair forces.
  const giraffe::Model& model = *g.model;
  const bool surface = geometry_ == GrainRodGeometry::surface;
  std::vector<ContactSite> contact_sites(g.pairs.size());
  for (std::size_t k = 0; k < g.pairs.size(); ++k) {
    const GrainRodResponse& r = responses[k];
    if (!r.active) continue;
    if (stats_.active_contacts == 0) stats_.first_contact_time = t1;
    ++stats_.active_contacts;
    const CandidatePair& c = g.pairs[k];
    next_.force[c.grain] += r.force;
    next_.moment[c.grain] += r.grain_moment;
    ContactSite& site = contact_sites[k];
    if (surface) {
      const CurvePoint& at = points[k];
      site.start = closest_point(g.elements.curve(c.site, g.scratch), x_start_[c.grain]).c;
      site.end = at.c;
      site.axis = at.dc.normalized();
      site.radius = g.elements.radius[static_cast<std::size_t>(c.site)];
    } else {
      site.start = g.scratch[static_cast<std::size_t>(c.site)];
      site.end = model.position(c.site);
      site.axis = model.triad(c.site).col(2);
      site.radius = g.radius[static_cast<std::size_t>(c.site)];
    }
  }
  if (with_grains && !g.pairs.empty())
    note_contacts(inspect_contacts(g.pairs, responses, contact_sites, x_start_, x_end_, grain_radius_), t1);
}

void CoupledSimulation::check_search_margin(Group& g, double margin, double t1) {
  // A node that moved farther than its share of the margin may have met a grain the broad
  // phase did not list: only such a grain, within reach of where the node ended, counts.
  const giraffe::Model& model = *g.model;
  const auto nodes = static_cast<std::size_t>(model.node_count());
  const bool surface = geometry_ == GrainRodGeometry::surface;
  const double budget = margin - half_travel_;
  std::vector<char> moved(nodes, 0);
  bool any = false;
  for (std::size_t n = 0; n < nodes; ++n) {
    moved[n] = (model.position(static_cast<int>(n)) - g.scratch[n]).norm() > budget ? 1 : 0;
    any = any || moved[n] != 0;
  }
  if (!any) return;
  std::vector<Eigen::Vector3d> x(nodes);
  for (std::size_t n = 0; n < nodes; ++n) x[n] = model.position(static_cast<int>(n));
  fill_sites(g, x);  // the sites where the step ended
  for (std::size_t k = 0; k < g.site_centre.size(); ++k) {
    bool site_moved = !surface && moved[k] != 0;
    for (int a = 0; surface && a < g.elements.count[k]; ++a)
      site_moved = site_moved || moved[static_cast<std::size_t>(g.elements.nodes[k][static_cast<std::size_t>(a)])] != 0;
    if (!site_moved || !unlisted_grain_near(g, static_cast<int>(k), g.site_centre[k], g.site_radius[k])) continue;
    ++stats_.missed_contact_risk;
    if (!warned_margin_ && !quiet_)
      std::cerr << "coupling: warning: at t = " << t1 << " s a rod node moved farther than the "
                << "grain search margin (" << budget << " m) towards a grain it was not checked against: "
                << "that contact may start a step late; decrease time.dt\n";
    warned_margin_ = true;
    break;
  }
}

bool CoupledSimulation::unlisted_grain_near(const Group& g, int site, const Eigen::Vector3d& centre,
                                            double radius) {
  // grains within touch + their half travel of the site's end sphere (the bins are at the
  // grains' mid-step positions), against the step's candidates of that site (sorted by site, grain)
  std::vector<CandidatePair> near;
  broad_.query(std::span<const Eigen::Vector3d>(&centre, 1), std::span<const double>(&radius, 1), x_mid_,
               grain_radius_, half_travel_, near);
  std::vector<Eigen::Vector3d> x;  // where the step ended (the element's centreline)
  if (geometry_ == GrainRodGeometry::surface)
    for (int n = 0; n < g.model->node_count(); ++n) x.push_back(g.model->position(n));
  for (const CandidatePair& c : near) {
    const CandidatePair listed{site, c.grain};
    if (geometry_ == GrainRodGeometry::surface && !touches(g, listed, x, x_mid_[c.grain], half_travel_)) continue;
    const auto at = std::lower_bound(g.pairs.begin(), g.pairs.end(), listed, [](const CandidatePair& p, const CandidatePair& q) {
      return p.site != q.site ? p.site < q.site : p.grain < q.grain;
    });
    if (at == g.pairs.end() || at->site != site || at->grain != c.grain) return true;
  }
  return false;
}

void CoupledSimulation::fill_sites(Group& g, std::span<const Eigen::Vector3d> x) const {
  if (geometry_ == GrainRodGeometry::node_spheres) {
    g.site_centre.assign(x.begin(), x.end());
    g.site_radius = g.radius;
    return;
  }
  const auto n = static_cast<std::size_t>(g.elements.size());
  g.site_centre.resize(n);
  g.site_radius.resize(n);
  for (std::size_t e = 0; e < n; ++e) {
    const Ball ball = enclosing_ball(g.elements.curve(static_cast<int>(e), x));
    g.site_centre[e] = ball.centre;
    g.site_radius[e] = ball.radius + g.elements.radius[e];
  }
}

bool CoupledSimulation::touches(const Group& g, const CandidatePair& c, std::span<const Eigen::Vector3d> nodes,
                                const Eigen::Vector3d& x, double slack) const {
  const double grain = grain_radius_[c.grain];
  const auto k = static_cast<std::size_t>(c.site);
  if (geometry_ == GrainRodGeometry::node_spheres) {
    const double touch = g.radius[k] + grain + slack;
    return (x - nodes[k]).squaredNorm() < touch * touch;
  }
  return distance_lower_bound(g.elements.curve(c.site, nodes), x) < g.elements.radius[k] + grain + slack;
}

io::ThreadChoice CoupledSimulation::threads_that_pay(int available) const {
  return coupling::threads_that_pay(available, grain_radius_.size(), def_.rods);
}

std::string CoupledSimulation::cost_summary() const {
  if (groups_.empty()) return {};
  const CouplingStats& c = stats_;
  std::ostringstream o;
  o << "rods: " << c.group_solves << " group solves, " << c.group_skips << " group steps skipped at rest, "
    << c.newton_iterations << " Newton iterations";
  if (c.group_solves > 0) o << " (" << static_cast<double>(c.newton_iterations) / static_cast<double>(c.group_solves) << " per solve)";
  if (c.components_solved + c.components_skipped > 0)
    o << ", " << c.components_solved << " independent components solved, " << c.components_skipped << " skipped";
  o << ", " << c.factorizations << " LU factorisations, " << c.cuts << " step cuts";
  if (c.rigid_steps > 0) o << ", " << c.rigid_steps << " rigid-part steps (prescribed, no FEM solve)";
  if (c.full_newton_retries > 0) o << ", " << c.full_newton_retries << " modified-Newton solves redone with full Newton";
  if (stats_.active_contacts > 0) o << "; first grain-rod contact at t = " << stats_.first_contact_time << " s";
  if (control_) o << "; " << control_->summary();
  if (world_) o << "; psy " << world_->neighbor_summary() << "; " << world_->sleep_summary();
  if (world_ && steps_ > 0)
    o << "; grain-rod: " << static_cast<double>(c.candidate_pairs) / static_cast<double>(steps_) << " candidate pairs and "
      << static_cast<double>(c.active_contacts) / static_cast<double>(steps_) << " contacts per step";
  return o.str();
}

SystemEnergy CoupledSimulation::energy(bool grain_contact, bool step_sums) const {
  SystemEnergy e;
  if (world_) {
    const std::optional<psy::World::StepSums> sums = step_sums ? world_->step_sums() : std::nullopt;
    e.grain_kinetic = sums ? sums->kinetic : world_->kinetic_energy();
    e.grain_contact = grain_contact ? world_->contact_energy() : 0.0;
    e.grain_gravity_work = initial_grain_potential_ - (sums ? sums->potential : world_->potential_energy());
    e.grain_rod_work_on_grains = work_on_grains_;
    e.grain_drag_dissipated = drag_dissipated_;
    e.grain_dissipated = world_->dissipated_energy();
    e.grain_wall_work = world_->wall_work();
    e.grain_applied_work = world_->applied_work();
  }
  // Each rod-group energy and the system energy it adds to (the grain-rod ones are giraffe's
  // ExternalContribution books).
  using giraffe::Energies;
  static constexpr std::pair<double SystemEnergy::*, double Energies::*> kFromRods[] = {
      {&SystemEnergy::rod_kinetic, &Energies::kinetic}, {&SystemEnergy::rod_strain, &Energies::strain},
      {&SystemEnergy::rod_contact, &Energies::contact}, {&SystemEnergy::rod_dissipated, &Energies::dissipated},
      {&SystemEnergy::rod_external_work, &Energies::external_work},
      {&SystemEnergy::grain_rod_contact, &Energies::external_contribution_potential},
      {&SystemEnergy::grain_rod_dissipated, &Energies::external_contribution_dissipated},
      {&SystemEnergy::grain_rod_work_on_rods, &Energies::external_contribution_work}};
  for (const Group& g : groups_) {
    const Energies r = g.model->energies();
    for (const auto& [to, from] : kFromRods) e.*to += r.*from;
  }
  return e;
}

Eigen::Vector3d CoupledSimulation::rod_position(int node) const {
  const NodeRef& n = node_map_.at(static_cast<std::size_t>(node));
  return groups_[static_cast<std::size_t>(n.group)].model->position(n.node);
}

Eigen::Vector3d CoupledSimulation::rod_velocity(int node) const {
  const NodeRef& n = node_map_.at(static_cast<std::size_t>(node));
  return groups_[static_cast<std::size_t>(n.group)].model->velocity(n.node);
}

Eigen::Vector3d CoupledSimulation::rod_rotation(int node) const {
  const NodeRef& n = node_map_.at(static_cast<std::size_t>(node));
  return groups_[static_cast<std::size_t>(n.group)].model->rotation(n.node);
}

std::vector<Eigen::Matrix<double, 6, 1>> CoupledSimulation::support_reactions() const {
  std::vector<Eigen::Matrix<double, 6, 1>> out(static_cast<std::size_t>(support_count_),
                                               Eigen::Matrix<double, 6, 1>::Zero());
  for (const Group& g : groups_) {
    std::vector<int> used(g.rods.size(), 0);
    for (const giraffe::SupportReaction& r : g.model->reactions()) {
      const auto local = static_cast<std::size_t>(r.rod);
      const int row = support_offset_[static_cast<std::size_t>(g.rods[local])] + used[local]++;
      if (row < support_count_) out[static_cast<std::size_t>(row)] = r.values;
    }
  }
  return out;
}

void CoupledSimulation::note_contacts(const ContactFindings& found, double t) {
  stats_.pass_through += found.pass_through;
  stats_.deep_first_contact += found.deep_first_contact;
  if (found.pass_through > 0 && !warned_pass_through_ && !quiet_)
    std::cerr << "coupling: warning: at t = " << t << " s a grain's centre crossed the axis of a rod "
              << "it touches (pass-through; counted in /stats/pass_through): the grain-rod penalty "
              << "is too soft for the impact speed (see the pass-through speed above)\n";
  warned_pass_through_ = warned_pass_through_ || found.pass_through > 0;
  if (found.deep_first_contact > 0 && !warned_deep_contact_ && !quiet_)
    std::cerr << "coupling: warning: at t = " << t << " s a grain-rod contact was first seen at a "
              << "penetration of " << found.deepest << " x the smaller radius (missed contact; "
              << "counted in /stats/deep_first_contact): decrease time.dt\n";
  warned_deep_contact_ = warned_deep_contact_ || found.deep_first_contact > 0;
}

}  // namespace coupling
