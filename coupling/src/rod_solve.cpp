// rod_solve, the rods' stage of the host step (host_stages.hpp): the search margin and the
// grains binned at mid-step, then per rod group its candidates, giraffe's steps with the grains
// prescribed, and f_str, m_str of its converged contacts.
#include <iostream>
#include <optional>
#include <sstream>

#include "coupling/contact_watch.hpp"
#include "coupling/grain_rod_contribution.hpp"
#include "coupling/grain_rod_search.hpp"
#include "coupling/grain_rod_surface_contribution.hpp"
#include "coupling/host_stages.hpp"
#include "io/errors.hpp"
#include "scoped_seconds.hpp"

namespace coupling {

namespace {

// Share of the node search margin kept for a node that is at rest at the start of a step: the
// contact that starts during the step moves it by a small fraction of its radius [-].
constexpr double kRestMargin = 0.05;

// Search margin [m]: half the grain travel over the step (grains are binned at mid-step) plus
// what a rod node can move: twice its travel over the group's last solved step (before any:
// twice the travel predicted from its velocity and acceleration), or a share of its radius. Not
// the prediction in every step: the trapezoidal rule keeps the undamped high-frequency modes of
// a stiff rod, whose nodal accelerations (and velocities) change sign from step to step with
// little travel; on the shaken sieve screen |a| H^2 grew to decimetres and the margin took in
// millions of grain-node pairs per step (5.6 M at t = 0.25 s). Sets search.x_mid, half_travel.
double search_margin(const HostStep& step, const GrainSide& grains, const RodSide& rods, GrainRodSearch& search) {
  const double H = step.t1 - step.t0;
  double node_travel = 0.0;
  search.half_travel = 0.0;
  search.x_mid.resize(grains.x_start.size());
  for (std::size_t i = 0; i < grains.x_start.size(); ++i) {
    search.x_mid[i] = 0.5 * (grains.x_start[i] + grains.x_end[i]);
    search.half_travel = std::max(search.half_travel, 0.5 * (grains.x_end[i] - grains.x_start[i]).norm());
  }
  for (const RodGroup& g : rods.groups) {
    if (g.last_travel >= 0.0) {
      node_travel = std::max(node_travel, 2.0 * g.last_travel);
      continue;
    }
    for (int n = 0; n < g.model->node_count(); ++n)
      node_travel = std::max(node_travel, 2.0 * g.model->velocity(n).norm() * H +
                                              g.model->acceleration(n).norm() * H * H);
  }
  return search.half_travel + node_travel + kRestMargin * rods.node_radius_max;
}

// The grains binned at mid-step, within reach of every group's sites at the step's start.
void bin_grains(const CoupledSetup& setup, const GrainSide& grains, double margin, RodSide& rods) {
  Eigen::AlignedBox3d sites;  // where the groups' sites ask from (solve_group)
  double site_radius_max = 0.0;
  for (RodGroup& g : rods.groups) {
    g.node_start.resize(static_cast<std::size_t>(g.model->node_count()));
    for (int n = 0; n < g.model->node_count(); ++n) g.node_start[static_cast<std::size_t>(n)] = g.model->position(n);
    fill_sites(g, setup.geometry, g.node_start);
    for (std::size_t k = 0; k < g.site_centre.size(); ++k) {
      sites.extend(g.site_centre[k]);
      site_radius_max = std::max(site_radius_max, g.site_radius[k]);
    }
  }
  rods.search.broad.bin(rods.search.x_mid, grains.radius_max + site_radius_max + margin, sites);
}

// Whether the group stays exactly at rest: at rest now, and no candidate touches its unmoved
// nodes at any (sub)step end (its residual is zero at a zero increment). It needs no solve.
bool group_rests(const RodGroup& g, const CoupledSetup& setup, const GrainSide& grains, double t1) {
  bool rest = true;
  for (std::size_t k = 0; rest && k < g.rods.size(); ++k)
    rest = g.model->rod_at_rest(static_cast<int>(k), t1 - g.model->time());
  for (std::size_t k = 0; rest && k < g.pairs.size(); ++k) {
    const CandidatePair& c = g.pairs[k];
    const Eigen::Vector3d& a = grains.x_start[c.grain];
    const Eigen::Vector3d& b = grains.x_end[c.grain];
    for (int j = 1; rest && j <= setup.fem_substeps; ++j)
      rest = !touches(g, setup.geometry, c, grains.radius[c.grain], g.node_start,
                      a + (static_cast<double>(j) / setup.fem_substeps) * (b - a));
  }
  return rest;
}

// The RunFailure of a group that did not converge.
[[noreturn]] void fail_group(const RodGroup& g, const HostStep& step, const giraffe::ModelDef& rods,
                             const giraffe::StepStatus& st) {
  std::ostringstream msg;
  msg << "step " << step.number << ", t = " << step.t1 << " s: rod group of rods";
  for (int r : g.rods) msg << " \"" << rods.rods[static_cast<std::size_t>(r)].name << "\"";
  msg << " did not converge (" << g.pairs.size() << " grain-rod candidates): " << st.message;
  throw io::RunFailure(msg.str());
}

// The counters of the contact watch, and one warning of each finding per run.
void note_contacts(const ContactFindings& found, double t, bool quiet, CouplingStats& stats, WarningsGiven& warned) {
  stats.pass_through += found.pass_through;
  stats.deep_first_contact += found.deep_first_contact;
  if (found.pass_through > 0 && !warned.pass_through && !quiet)
    std::cerr << "coupling: warning: at t = " << t << " s a grain's centre crossed the axis of a rod "
              << "it touches (pass-through; counted in /stats/pass_through): the grain-rod penalty "
              << "is too soft for the impact speed (see the pass-through speed above)\n";
  warned.pass_through = warned.pass_through || found.pass_through > 0;
  if (found.deep_first_contact > 0 && !warned.deep_contact && !quiet)
    std::cerr << "coupling: warning: at t = " << t << " s a grain-rod contact was first seen at a "
              << "penetration of " << found.deepest << " x the smaller radius (missed contact; "
              << "counted in /stats/deep_first_contact): decrease time.dt\n";
  warned.deep_contact = warned.deep_contact || found.deep_first_contact > 0;
}

// f_str, m_str (Eq. 2-3) from the converged pair forces into `reactions`, with the contact
// watch over where each active pair touched the rod.
void collect_reactions(const RodGroup& g, const CoupledSetup& setup, const GrainSide& grains,
                       std::span<const GrainRodResponse> responses, std::span<const CurvePoint> points,
                       const HostStep& step, GrainLoads& reactions, CouplingStats& stats, WarningsGiven& warned) {
  const giraffe::Model& model = *g.model;
  const bool surface = setup.geometry == GrainRodGeometry::surface;
  std::vector<ContactSite> contact_sites(g.pairs.size());
  for (std::size_t k = 0; k < g.pairs.size(); ++k) {
    const GrainRodResponse& r = responses[k];
    if (!r.active) continue;
    if (stats.active_contacts == 0) stats.first_contact_time = step.t1;
    ++stats.active_contacts;
    const CandidatePair& c = g.pairs[k];
    reactions.force[c.grain] += r.force;
    reactions.moment[c.grain] += r.grain_moment;
    ContactSite& site = contact_sites[k];
    if (surface) {
      const CurvePoint& at = points[k];
      site.start = closest_point(g.elements.curve(c.site, g.node_start), grains.x_start[c.grain]).c;
      site.end = at.c;
      site.axis = at.dc.normalized();
      site.radius = g.elements.radius[static_cast<std::size_t>(c.site)];
    } else {
      site.start = g.node_start[static_cast<std::size_t>(c.site)];
      site.end = model.position(c.site);
      site.axis = model.triad(c.site).col(2);
      site.radius = g.radius[static_cast<std::size_t>(c.site)];
    }
  }
  if (step.with_grains && !g.pairs.empty())
    note_contacts(inspect_contacts(g.pairs, responses, contact_sites, grains.x_start, grains.x_end, grains.radius),
                  step.t1, setup.quiet, stats, warned);
}

// One group over the host step: its candidates; skipped at rest, else caught up with the host
// when behind it and stepped fem_substeps times with the grains' contribution; its reactions
// and the search margin's watch.
void solve_group(RodGroup& g, const HostStep& step, const CoupledSetup& setup, const GrainSide& grains,
                 double margin, GrainRodSearch& search, GrainLoads& reactions, CouplingStats& stats,
                 WarningsGiven& warned) {
  giraffe::Model& model = *g.model;
  const auto nodes = static_cast<std::size_t>(model.node_count());
  if (step.with_grains) {  // bin_grains gathered the positions for the broad phase
    const ScopedSeconds timer(stats.broad_phase_seconds);
    find_candidates(g, setup.geometry, grains.radius, margin, search);
  } else {
    g.pairs.clear();
    g.node_start.resize(nodes);
    for (std::size_t n = 0; n < nodes; ++n) g.node_start[n] = model.position(static_cast<int>(n));
  }
  stats.candidate_pairs += static_cast<long>(g.pairs.size());
  const double t0 = step.t0, t1 = step.t1;
  if (group_rests(g, setup, grains, t1)) {
    ++stats.group_skips;
    g.last_travel = 0.0;
    return;
  }
  // A skipped group is behind the host. Without loads or prescribed motions its equations do
  // not depend on time, so it goes on from its own clock; otherwise it catches up first (at
  // rest and unloaded until t0: that step is exact).
  if (!g.time_invariant && model.time() < t0 - 1e-9 * setup.dt) {
    const ScopedSeconds timer(stats.rod_seconds);
    const giraffe::StepStatus st = model.step(t0 - model.time(), nullptr);
    count_rod_step(st, setup.quiet, stats);
    if (!st.converged) fail_group(g, step, setup.def.rods, st);
  }
  const double m0 = model.time(), m1 = m0 + (t1 - t0);  // the step on the model's clock
  std::vector<Eigen::Vector3d> omega;
  if (setup.law.friction > 0.0 && !g.pairs.empty()) {
    omega.resize(nodes);
    for (std::size_t n = 0; n < nodes; ++n) omega[n] = model.angular_velocity(static_cast<int>(n));
  }
  GrainMotion motion;
  if (step.with_grains) motion = {m0, m1, grains.x_start, grains.x_end, grains.omega, grains.radius};
  const bool surface = setup.geometry == GrainRodGeometry::surface;
  std::optional<GrainRodContribution> on_nodes;
  std::optional<GrainRodSurfaceContribution> on_surface;
  if (surface) on_surface.emplace(setup.law, motion, g.elements, g.pairs, omega);
  else on_nodes.emplace(setup.law, motion, g.pairs, omega);
  giraffe::ExternalContribution* contribution =
      surface ? static_cast<giraffe::ExternalContribution*>(&*on_surface) : &*on_nodes;
  const double h = (t1 - t0) / setup.fem_substeps;
  for (int k = 0; k < setup.fem_substeps; ++k) {
    // The last substep lands exactly on t1.
    const double sub = k + 1 == setup.fem_substeps ? m1 - model.time() : h;
    giraffe::StepStatus st;
    {
      const ScopedSeconds timer(stats.rod_seconds);
      st = model.step(sub, g.pairs.empty() ? nullptr : contribution);
    }
    count_rod_step(st, setup.quiet, stats);
    if (!st.converged) fail_group(g, step, setup.def.rods, st);
  }
  const auto responses = surface ? on_surface->responses() : on_nodes->responses();
  collect_reactions(g, setup, grains, responses, surface ? on_surface->points() : std::span<const CurvePoint>(),
                    step, reactions, stats, warned);
  g.last_travel = 0.0;
  for (std::size_t n = 0; n < nodes; ++n)
    g.last_travel = std::max(g.last_travel, (model.position(static_cast<int>(n)) - g.node_start[n]).norm());
  if (!step.with_grains) return;
  const double budget = margin - search.half_travel;
  if (!outran_search_margin(g, setup.geometry, grains.radius, budget, search)) return;
  ++stats.missed_contact_risk;
  if (!warned.search_margin && !setup.quiet)
    std::cerr << "coupling: warning: at t = " << t1 << " s a rod node moved farther than the "
              << "grain search margin (" << budget << " m) towards a grain it was not checked against: "
              << "that contact may start a step late; decrease time.dt\n";
  warned.search_margin = true;
}

}  // namespace

void count_rod_step(const giraffe::StepStatus& st, bool quiet, CouplingStats& stats) {
  ++stats.group_solves;
  stats.newton_iterations += st.iterations;
  stats.factorizations += st.factorizations;
  stats.rigid_steps += st.rigid_steps;
  stats.rod_assembly_seconds += st.assembly_seconds;
  stats.rod_linear_seconds += st.factor_seconds;
  stats.components_solved += st.solved_components;
  stats.components_skipped += st.skipped_components;
  stats.cuts += st.cuts;
  stats.full_newton_retries += st.full_newton_retries;
  if (!st.notice.empty() && !quiet) std::cerr << st.notice;  // a linear rod past its linear_limit
}

void solve_rods(const HostStep& step, const CoupledSetup& setup, const GrainSide& grains, RodSide& rods,
                GrainLoads& at_step_end, CouplingStats& stats, WarningsGiven& warned) {
  at_step_end.set_zero();
  double margin = 0.0;
  if (step.with_grains) {
    margin = search_margin(step, grains, rods, rods.search);
    const ScopedSeconds timer(stats.broad_phase_seconds);
    bin_grains(setup, grains, margin, rods);
  }
  for (RodGroup& g : rods.groups) solve_group(g, step, setup, grains, margin, rods.search, at_step_end, stats, warned);
}

}  // namespace coupling
