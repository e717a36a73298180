// Sleeping grains (psy/sleep.hpp): the rest checks, the clusters that fall asleep, the wake
// rules, the frozen contacts, and the integration stages over the awake grains while some
// sleep. After Box2D's islands (a set sleeps once every member has been still for the window)
// and Chrono's sleeping bodies (woken by contact with a moving one), with one change: a cluster
// need not be a whole connected component, only grains whose partners are all at rest, since a
// bed is one component and one rattler in it would keep all of it awake; the frozen forces'
// balance check then wakes a sleeper its awake neighbour pushes or leaves.
#include <algorithm>
#include <cmath>

#include "body_forces.hpp"
#include "psy/contact_laws.hpp"
#include "psy/integrator.hpp"
#include "pair_collect.hpp"
#include "parallel.hpp"
#include "psy/step_limits.hpp"
#include "psy/world.hpp"

namespace psy {


void World::choose_sleep() {
  SleepScales s;
  s.gravity = def_.gravity.norm();
  s.radius = r_mean_;
  s.dt = dt_;
  s.grains = static_cast<long>(particles_.size());
  s.sliding_laws = def_.grain_grain.tangential == TangentialLaw::sliding &&
                   def_.grain_wall.tangential == TangentialLaw::sliding;
  sleep_ = choose_sleep_thresholds(def_.sleep, s);
  const std::size_t n = particles_.size();
  asleep_.assign(n, 0);
  quiet_since_.assign(n, 0.0);
  quiet_position_ = particles_.position;
  check_velocity_ = particles_.velocity;
  rest_force_.assign(n, Vec3::Zero());
  unbalance_.assign(n, Vec3::Zero());
}

// The load of pair (i, j) on i now, as the pair stage forms it (Eq. 7 with the dashpot of
// Eq. 10, the friction of Eq. 13-14 at the current sliding velocity, Eq. 5), frozen with the
// pair; its energy: Hertz's spring.
// `normal`, if given: |f_n| of Eq. (7) with (10), 0 apart.
World::FrozenPair World::frozen_pair(std::uint32_t i, std::uint32_t j, double* normal) const {
  const ParticleStore& p = particles_;
  const ContactLawDef& law = def_.grain_grain;
  FrozenPair e{i, j, Vec3::Zero(), 0.0};
  if (normal) *normal = 0.0;
  const Vec3 d = p.position[j] - p.position[i];
  const double dist = d.norm();
  if (!(dist > 0.0)) return e;
  ContactKinematics k;
  k.normal = d / dist;  // from i towards j
  k.overlap = p.radius[i] + p.radius[j] - dist;
  if (k.overlap > 0.0) {
    const PairProperties pp =
        grain_pair(p.radius[i], p.mass[i], p.material[i], p.radius[j], p.mass[j], p.material[j]);
    k.overlap_rate = -(p.velocity[j] - p.velocity[i]).dot(k.normal);
    k.sliding_velocity = sliding_velocity(law.sliding_velocity, k.normal, p.velocity[i],
                                          p.angular_velocity[i], p.radius[i], p.velocity[j],
                                          p.angular_velocity[j], p.radius[j]);
    double inv_mt = p.inv_mass[i] + p.inv_mass[j];
    if (law.sliding_velocity == SlidingVelocity::contact_point)
      inv_mt += p.radius[i] * p.radius[i] * p.inv_inertia[i] + p.radius[j] * p.radius[j] * p.inv_inertia[j];
    k.tangential_mass = 1.0 / inv_mt;
    const double fn = hertz_normal_force(k, pp);
    if (normal) *normal = std::abs(fn);
    e.force = -fn * k.normal + sliding_friction(k, fn, pp.friction, dt_);  // fn > 0 pushes i away
    e.energy = hertz_energy(pp, k.overlap);
  }
  if (near_field_cutoff_ > 0.0 && dist < near_field_cutoff_)
    e.force += near_field_force(dist, law.near_field) * k.normal;  // Eq. (5): + towards j
  return e;
}

// At each rest check, per awake grain: at rest now or not; then the grains at rest for the
// window whose interacting partners (the list's pairs) are all at rest for it too, or asleep,
// fall asleep: a cluster of them together, its contacts frozen.
void World::sleep_check() {
  const ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const double now = time_ + dt_;  // the stages' time: the end of this step
  const double v2 = sleep_.speed * sleep_.speed;
  std::vector<unsigned char>& ready = sleep_scratch_;
  ready.assign(n, 0);
  bool any = false;
  const double interval = static_cast<double>(sleep_.check_steps) * dt_;
  const double dv_max = sleep_.acceleration * interval;  // the mean net force's bound, per mass
  for (std::size_t i = 0; i < n; ++i) {
    if (asleep_[i]) continue;
    const double reach = sleep_.distance * p.radius[i];
    bool rest = p.velocity[i].squaredNorm() < v2 &&
                p.radius[i] * p.radius[i] * p.angular_velocity[i].squaredNorm() < v2 &&
                (p.velocity[i] - check_velocity_[i]).squaredNorm() < dv_max * dv_max &&
                (p.position[i] - quiet_position_[i]).squaredNorm() < reach * reach;
    check_velocity_[i] = p.velocity[i];
    if (rest && external_loads_)
      rest = external_force_[i].isZero(0.0) && external_moment_[i].isZero(0.0);
    if (rest && moving_walls_)
      for (std::uint32_t c = wall_candidate_row_[i]; c < wall_candidate_row_[i + 1]; ++c)
        rest = rest && !(wall_touching_[c] && walls_[wall_candidates_[c]].motion.type != MotionDef::Type::none);
    if (!rest) quiet_since_[i] = now, quiet_position_[i] = p.position[i];
    ready[i] = rest && now - quiet_since_[i] >= sleep_.time * (1.0 - 1e-12);
    any = any || ready[i];
  }
  if (!any) return;
  // A grain at rest next to one that is not stays awake (its neighbour may still push it); the
  // others, and so every cluster of them, fall asleep together.
  const std::size_t np = neighbors_.size();
  const std::uint32_t* first = neighbors_.firsts().data();
  const std::uint32_t* second = neighbors_.seconds().data();
  std::vector<unsigned char>& blocked = sleep_blocked_;
  blocked.assign(n, 0);
  for (std::size_t k = 0; k < np; ++k) {
    if (!(pair_active_[k] & detail::pair_interacting)) continue;
    const std::uint32_t i = first[k], j = second[k];
    if (!ready[j] && !asleep_[j]) blocked[i] = 1;
    if (!ready[i] && !asleep_[i]) blocked[j] = 1;
  }
  std::size_t fell = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ready[i] || blocked[i]) continue;
    ParticleStore& q = particles_;
    // Its kinetic energy, at most 1/2 m speed^2 (+ the same in rotation), leaves the ledger as
    // dissipated: the grain stops.
    dissipated_ += 0.5 * q.mass[i] * q.velocity[i].squaredNorm() +
                   0.5 / q.inv_inertia[i] * q.angular_velocity[i].squaredNorm();
    rest_force_[i] = q.force[i];  // its weight and every contact load, frozen
    unbalance_[i] = Vec3::Zero();
    asleep_[i] = 2;  // 2: fell asleep now (1 after the frozen pairs below)
    ++fell;
  }
  if (fell == 0) return;
  // The interacting pairs with both grains asleep now and one new: frozen. The load an old
  // sleeper had from a new one was live: it joins its frozen sum.
  // A pair of a new sleeper and an awake grain stays live (listed, evaluated every step): its
  // load leaves the sleeper's frozen sum.
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = first[k], j = second[k];
    if (!(pair_active_[k] & detail::pair_interacting) || (asleep_[i] != 2 && asleep_[j] != 2))
      continue;
    if (!asleep_[i] || !asleep_[j]) {
      const Vec3 f = frozen_pair(i, j).force;
      if (asleep_[i]) rest_force_[i] -= f;
      else rest_force_[j] += f;
      continue;
    }
    if (asleep_[i] == 1 && asleep_[j] == 1) continue;
    const FrozenPair e = frozen_pair(i, j);
    frozen_.push_back(e);
    frozen_energy_ += e.energy;
    if (asleep_[i] == 1) rest_force_[i] += e.force;
    if (asleep_[j] == 1) rest_force_[j] -= e.force;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (asleep_[i] == 2) {
      asleep_[i] = 1;  // stopped once its pairs' loads are taken at the stage's velocities
      particles_.velocity[i] = particles_.angular_velocity[i] = Vec3::Zero();
      particles_.force[i] = particles_.moment[i] = dissipative_force_[i] = Vec3::Zero();
    }
  sleepers_ += fell;
  sleep_changed_ = true;
  ++sleep_events_;
}

// The wake rules (sleep.hpp), then the woken grains rejoin with their full load of this step.
void World::wake_check() {
  ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const double v2 = sleep_.speed * sleep_.speed;
  std::vector<std::uint32_t>& woken = sleep_woken_;
  woken.clear();
  const std::uint32_t* first = neighbors_.firsts().data();
  const std::uint32_t* second = neighbors_.seconds().data();
  for (std::uint32_t k : mixed_pairs_) {  // an awake grain faster than the threshold within reach
    const std::uint32_t i = first[k], j = second[k];
    const std::uint32_t s = asleep_[i] ? i : j, a = asleep_[i] ? j : i;
    if (p.velocity[a].squaredNorm() >= v2 ||
        p.radius[a] * p.radius[a] * p.angular_velocity[a].squaredNorm() >= v2)
      woken.push_back(s), ++wakes_by_contact_;
  }
  // Its frozen and live loads no longer balance: their mean over a check interval (the sum of
  // this interval's steps; a sleeper that joined the boundary within it counts from then) is
  // more than the wake level plus the friction its live contacts can carry, mu |f_n| each (the
  // regularised law of Eq. 13-14 gives a stopped grain next to a creeping one a friction load
  // anywhere in its cone: a reaction, not a disturbance).
  const bool check = (steps_ + 1) % sleep_.check_steps == 0;
  const double steps = static_cast<double>(sleep_.check_steps);
  if (check) {
    std::vector<double>& cone = sleep_cone_;
    cone.assign(n, 0.0);
    for (std::uint32_t k : mixed_pairs_) {
      if (!(pair_active_[k] & detail::pair_interacting)) continue;
      double fn = 0.0;
      frozen_pair(first[k], second[k], &fn);
      cone[first[k]] += fn, cone[second[k]] += fn;
    }
  }
  const double mu = def_.grain_grain.friction;
  for (std::uint32_t s : boundary_) {
    unbalance_[s] += p.force[s] + rest_force_[s];
    if (check) {
      const double fmax = steps * (p.mass[s] * sleep_.wake_acceleration + mu * sleep_cone_[s]);
      if (unbalance_[s].squaredNorm() >= fmax * fmax) woken.push_back(s), ++wakes_by_force_;
    }
    if (moving_walls_)  // a moving wall touches it
      for (std::uint32_t c = wall_candidate_row_[s]; c < wall_candidate_row_[s + 1]; ++c)
        if (wall_touching_[c] && walls_[wall_candidates_[c]].motion.type != MotionDef::Type::none)
          woken.push_back(s);
  }
  if (check) std::fill(unbalance_.begin(), unbalance_.end(), Vec3::Zero());
  if (external_loads_)  // a load from a structure (a rod) acts on it
    for (std::size_t i = 0; i < n; ++i)
      if (asleep_[i] && !(external_force_[i].isZero(0.0) && external_moment_[i].isZero(0.0)))
        woken.push_back(static_cast<std::uint32_t>(i));
  if (woken.empty()) return;
  wake(woken);
}

void World::wake(std::span<const std::uint32_t> slots) {
  ParticleStore& p = particles_;
  std::size_t count = 0;
  for (std::uint32_t s : slots) {
    if (asleep_[s] != 1) continue;
    asleep_[s] = 0;
    quiet_since_[s] = time_ + dt_;
    quiet_position_[s] = p.position[s];
    check_velocity_[s] = Vec3::Zero();
    unbalance_[s] = Vec3::Zero();
    // This step's load: the live part (pairs with awake grains) and the frozen sum, which holds
    // its weight and external loads as they were; the frozen pairs are listed from the next step.
    // (A grain with an external load does not fall asleep: the one acting now is new.)
    p.force[s] += rest_force_[s];
    if (external_loads_) p.force[s] += external_force_[s], p.moment[s] += external_moment_[s];
    rest_force_[s] = Vec3::Zero();
    ++count;
  }
  if (count == 0) return;
  // The frozen pairs of a woken grain: the other's frozen sum loses the pair (listed again,
  // it is then live).
  std::size_t kept = 0;
  for (const FrozenPair& e : frozen_) {
    if (asleep_[e.i] && asleep_[e.j]) {
      frozen_[kept++] = e;
      continue;
    }
    frozen_energy_ -= e.energy;
    if (asleep_[e.i]) rest_force_[e.i] -= e.force;
    if (asleep_[e.j]) rest_force_[e.j] += e.force;
  }
  frozen_.resize(kept);
  sleepers_ -= count;
  sleep_changed_ = true;
  ++wake_events_;
}

void World::run_sleep_stage() {
  if (!sleep_.enabled) return;
  if (sleepers_ > 0) wake_check();
  if ((steps_ + 1) % sleep_.check_steps == 0) sleep_check();
  ParticleStore& p = particles_;
  for (std::uint32_t s : boundary_)  // the live loads of this step are read: start again at zero
    if (asleep_[s]) p.force[s] = p.moment[s] = dissipative_force_[s] = Vec3::Zero();
  if (sleep_changed_) {
    awake_.clear();
    for (std::size_t i = 0; i < asleep_.size(); ++i)
      if (!asleep_[i]) awake_.push_back(static_cast<std::uint32_t>(i));
  }
  grain_steps_asleep_ += static_cast<double>(sleepers_);
}

// After a build of the lists with sleepers: the listed pairs joining a sleeper to an awake
// grain, and the sleepers that may get a live load (from those pairs or a moving wall).
void World::list_sleep_boundary() {
  mixed_pairs_.clear();
  boundary_.clear();
  sleep_changed_ = false;
  if (sleepers_ == 0) return;
  const std::size_t np = neighbors_.size(), n = particles_.size();
  std::vector<unsigned char>& mark = sleep_scratch_;
  mark.assign(n, 0);
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = neighbors_.first(k), j = neighbors_.second(k);
    if (asleep_[i] == asleep_[j]) continue;
    mixed_pairs_.push_back(static_cast<std::uint32_t>(k));
    mark[asleep_[i] ? i : j] = 1;
  }
  for (std::uint32_t i : wall_particles_)
    if (asleep_[i]) mark[i] = 1;  // only moving planes are candidates of a sleeper
  for (std::size_t i = 0; i < n; ++i)
    if (mark[i]) boundary_.push_back(static_cast<std::uint32_t>(i));
}

std::string World::sleep_summary() const {
  if (!sleep_.enabled) return "sleeping grains off";
  const double all = static_cast<double>(particles_.size()) * static_cast<double>(steps_);
  return format_text("sleeping grains: %.4g grain-steps asleep (%.1f %% of %.4g), %zu asleep now, "
                     "%ld times a cluster fell asleep, %ld wakes (grains woken by a moving "
                     "grain %ld, by their forces %ld)",
                     grain_steps_asleep_, all > 0 ? 100.0 * grain_steps_asleep_ / all : 0.0, all,
                     sleepers_, sleep_events_, wake_events_, wakes_by_contact_, wakes_by_force_);
}

// The stages over the awake grains while some sleep (the sleepers' v, omega, f and m are zero,
// their x fixed). Summed in the order of the awake list, in fixed chunks: the same for any
// thread count.
void World::kick_awake(double half_dt) {
  ParticleStore& p = particles_;
  const bool spin = !spin_free_;
  detail::parallel_ranges(0, awake_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t a = b; a < e; ++a) {
      const std::uint32_t i = awake_[a];
      if (spin)
        kick_particle(p.velocity[i], p.angular_velocity[i], p.force[i], p.moment[i], half_dt,
                      p.inv_mass[i], p.inv_inertia[i]);
      else
        p.velocity[i] += half_dt * p.inv_mass[i] * p.force[i];
    }
  });
}

double World::drift_awake() {
  ParticleStore& p = particles_;
  const Vec3* x0 = neighbors_.build_positions().data();
  const bool check = neighbors_.build_positions().size() == p.size();
  return detail::parallel_ranges_max(0, awake_.size(), [&](std::size_t b, std::size_t e) {
    double moved2 = 0.0;
    for (std::size_t a = b; a < e; ++a) {
      const std::uint32_t i = awake_[a];
      p.position[i] += dt_ * p.velocity[i];
      if (check) moved2 = std::max(moved2, (p.position[i] - x0[i]).squaredNorm());
    }
    return moved2;
  });
}

void World::body_loads_awake() {
  ParticleStore& p = particles_;
  const Vec3 g = def_.gravity;
  detail::parallel_ranges(0, awake_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t a = b; a < e; ++a) {
      const std::uint32_t i = awake_[a];
      p.force[i] = gravity_force(p.mass[i], g);
      p.moment[i] = Vec3::Zero();
      if (external_loads_) p.force[i] += external_force_[i], p.moment[i] = external_moment_[i];
      if (!applied_force_.empty()) p.force[i] += applied_force_[i];
      dissipative_force_[i] = Vec3::Zero();
    }
  });
}

// load_power's chunked sum over the awake grains, with the closing kick (and the implicit drag
// of Eq. 4, integrator.hpp) in the same pass.
double World::closing_kick_awake(double half_dt) {
  constexpr std::size_t chunk = 1024;
  ParticleStore& p = particles_;
  const std::size_t na = awake_.size();
  power_parts_.resize((na + chunk - 1) / chunk);
  const double c = def_.drag;
  const Vec3 vf = def_.fluid_velocity;
  const bool spin = !spin_free_;
  detail::parallel_chunks(na, chunk, [&](std::size_t part) {
    double sum = 0.0;
    for (std::size_t a = part * chunk, end = std::min(na, a + chunk); a < end; ++a) {
      const std::uint32_t i = awake_[a];
      Vec3& v = p.velocity[i];
      if (c == 0.0) {
        v += half_dt * p.inv_mass[i] * p.force[i];
      } else {
        kick_velocity_with_drag(v, p.force[i], half_dt, p.inv_mass[i], c, vf);
      }
      sum += dissipative_force_[i].dot(v);
      if (spin) {
        p.angular_velocity[i] += half_dt * p.inv_inertia[i] * p.moment[i];
        const Vec3 m = external_loads_ ? Vec3(p.moment[i] - external_moment_[i]) : p.moment[i];
        sum += m.dot(p.angular_velocity[i]);
      }
    }
    power_parts_[part] = sum;
  });
  double power = 0.0;
  for (double part : power_parts_) power += part;
  return power;
}

}  // namespace psy
