#include "psy/world.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "psy/body_forces.hpp"
#include "psy/contact_laws.hpp"
#include "psy/generate.hpp"
#include "psy/integrator.hpp"
#include "psy/pair_law.hpp"
#include "parallel.hpp"

namespace psy {

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::opening_kick: return "opening_kick";
    case Stage::drift: return "drift";
    case Stage::neighbours: return "neighbours";
    case Stage::body_loads: return "body_loads";
    case Stage::pair_forces: return "pair_forces";
    case Stage::wall_loads: return "wall_loads";
    case Stage::closing_kick: return "closing_kick";
  }
  return "?";
}

World::World(const SceneDef& def) : def_(def) {
  if (def_.generate) {
    const std::vector<ParticleDef> extra = generate_particles(*def_.generate);
    def_.particles.insert(def_.particles.end(), extra.begin(), extra.end());
    def_.generate.reset();
  }
  const TimeStepChoice choice = choose_time_step(def_);
  dt_ = choice.dt;
  dt_reason_ = choice.reason;
  def_.dt = dt_;
  if (!(dt_ > 0.0)) throw std::invalid_argument("psy::World: time step must be positive");

  double r_sum = 0.0;
  for (const ParticleDef& p : def_.particles) {
    particles_.add(p.position, p.velocity, p.angular_velocity, p.radius,
                   def_.materials.at(p.material).density, p.material);
    r_sum += p.radius;
  }
  const std::size_t n = particles_.size();
  skin_ = def_.neighbor_skin > 0.0 ? def_.neighbor_skin
                                   : (n > 0 ? 0.2 * r_sum / static_cast<double>(n) : 0.0);
  near_field_cutoff_ = def_.grain_grain.near_field.cutoff;
  walls_ = expand_walls(def_.walls);
  if (walls_.size() > 65535) throw std::invalid_argument("psy::World: more than 65535 wall planes");
  build_material_tables();
  external_force_.assign(n, Vec3::Zero());
  external_moment_.assign(n, Vec3::Zero());
  wall_history_.assign(n * walls_.size(), Vec3::Zero());
  wall_touching_.assign(n * walls_.size(), 0);
  wall_velocity_.resize(walls_.size());
  wall_point_.resize(walls_.size());
  dissipative_force_.assign(n, Vec3::Zero());
  wall_dissipative_power_.assign(n, 0.0);
  wall_power_.assign(n, 0.0);

  run_stage(Stage::neighbours);
  run_stage(Stage::body_loads);
  run_stage(Stage::pair_forces);
  run_stage(Stage::wall_loads);
  last_power_ = load_power();
  for (std::size_t i = 0; i < n; ++i)
    particles_.force[i] += drag_force(def_.drag, particles_.velocity[i], def_.fluid_velocity);
}

void World::build_material_tables() {
  const std::size_t nm = def_.materials.size();
  grain_materials_.assign(nm * nm, {});
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b) {
      const MaterialDef& ma = def_.materials[a];
      const MaterialDef& mb = def_.materials[b];
      const auto [xi, mu] =
          pair_law(def_.grain_grain, static_cast<int>(a), static_cast<int>(b), true);
      grain_materials_[a * nm + b] = {
          effective_modulus(ma.youngs_modulus, ma.poisson_ratio, mb.youngs_modulus,
                            mb.poisson_ratio),
          effective_shear_modulus(ma.youngs_modulus, ma.poisson_ratio, mb.youngs_modulus,
                                  mb.poisson_ratio),
          xi, mu};
    }
  wall_materials_.assign(walls_.size() * nm, {});
  for (std::size_t w = 0; w < walls_.size(); ++w)
    for (std::size_t a = 0; a < nm; ++a) {
      const MaterialDef& ma = def_.materials[a];
      const int wm = walls_[w].material;
      const auto [xi, mu] = pair_law(def_.grain_wall, static_cast<int>(a), wm, false);
      PairMaterial& pm = wall_materials_[w * nm + a];
      pm.damping_ratio = xi;
      pm.friction = mu;
      if (wm < 0) {
        pm.modulus = rigid_wall_modulus(ma.youngs_modulus, ma.poisson_ratio);
        pm.shear_modulus = rigid_wall_shear_modulus(ma.youngs_modulus, ma.poisson_ratio);
      } else {
        const MaterialDef& mw = def_.materials.at(wm);
        pm.modulus = effective_modulus(ma.youngs_modulus, ma.poisson_ratio, mw.youngs_modulus,
                                       mw.poisson_ratio);
        pm.shear_modulus = effective_shear_modulus(ma.youngs_modulus, ma.poisson_ratio,
                                                   mw.youngs_modulus, mw.poisson_ratio);
      }
    }
}

// A particle moves less than skin/2 until the next rebuild, so a fixed plane farther than
// r + skin now cannot touch it before then (and any contact it had was dropped already).
// Moving planes are candidates of every particle.
void World::build_wall_candidates() {
  const ParticleStore& p = particles_;
  const std::size_t n = p.size();
  const bool centers = def_.grain_wall.sliding_velocity == SlidingVelocity::centers;
  wall_candidate_row_.assign(n + 1, 0);
  wall_candidates_.clear();
  wall_coefficients_.clear();
  wall_particles_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t w = 0; w < walls_.size(); ++w)
      if (walls_[w].motion.type != MotionDef::Type::none ||
          plane_distance(walls_[w], p.position[i], position_time_) < p.radius[i] + skin_) {
        wall_candidates_.push_back(static_cast<std::uint16_t>(w));
        // m_t: the grain's mass, or with the contact point's rotation 1/(1/m + r^2/j).
        const double r = p.radius[i];
        const double mt = centers ? p.mass[i] : 1.0 / (p.inv_mass[i] + r * r * p.inv_inertia[i]);
        wall_coefficients_.push_back(pair_coefficients(grain_wall(i, w), mt));
      }
    wall_candidate_row_[i + 1] = static_cast<std::uint32_t>(wall_candidates_.size());
    if (wall_candidate_row_[i + 1] > wall_candidate_row_[i])
      wall_particles_.push_back(static_cast<std::uint32_t>(i));
  }
}

// Eq. (8), (10), (11) and the tangential factors of every listed pair, which stay fixed
// until the next rebuild (radii, masses and materials do not change).
void World::build_pair_coefficients() {
  const ParticleStore& p = particles_;
  const std::size_t np = neighbors_.size();
  const bool contact_point =
      def_.grain_grain.sliding_velocity == SlidingVelocity::contact_point;
  pair_coefficients_.resize(np);
  detail::parallel_for(0, np, [&](std::size_t k) {
    const std::uint32_t i = neighbors_.first(k), j = neighbors_.second(k);
    // 1/m_t = 1/m_i + 1/m_j (+ r^2/j of each sphere when the contact point slides).
    double inv_mt = p.inv_mass[i] + p.inv_mass[j];
    if (contact_point)
      inv_mt += p.radius[i] * p.radius[i] * p.inv_inertia[i] +
                p.radius[j] * p.radius[j] * p.inv_inertia[j];
    pair_coefficients_[k] = pair_coefficients(
        grain_pair(p.radius[i], p.mass[i], p.material[i], p.radius[j], p.mass[j], p.material[j]),
        1.0 / inv_mt);
  });
}

void World::set_external_loads(std::span<const Vec3> forces, std::span<const Vec3> moments) {
  if (forces.size() != particles_.size() || moments.size() != particles_.size())
    throw std::invalid_argument("psy::World::set_external_loads: one load per particle expected");
  external_force_.assign(forces.begin(), forces.end());
  external_moment_.assign(moments.begin(), moments.end());
}

PairProperties World::grain_pair(double ri, double mi, int ai, double rj, double mj,
                                 int aj) const {
  const PairMaterial& m = grain_materials_[ai * def_.materials.size() + aj];
  return {effective_radius(ri, rj), m.modulus, m.shear_modulus, effective_mass(mi, mj),
          m.damping_ratio, m.friction};
}

PairProperties World::grain_wall(std::size_t i, std::size_t w) const {
  const ParticleStore& p = particles_;
  const PairMaterial& m = wall_materials_[w * def_.materials.size() + p.material[i]];
  return {p.radius[i], m.modulus, m.shear_modulus, p.mass[i], m.damping_ratio, m.friction};
}

void World::step() {
  position_time_ = time_ + dt_;  // drift moves the positions to the end of the step
  for (Stage s : step_stages) run_stage(s);
  time_ += dt_;
  ++steps_;
}

void World::run_stage(Stage s) {
  const double t0 = omp_get_wtime();
  const std::size_t n = particles_.size();
  switch (s) {
    case Stage::opening_kick:
      kick_half(particles_, dt_, 0, n);
      dissipated_ -= 0.5 * dt_ * last_power_.nonelastic;
      wall_work_ += 0.5 * dt_ * last_power_.wall;
      break;
    case Stage::drift:
      drift(particles_, dt_, 0, n);
      break;
    case Stage::neighbours:
      if (neighbors_.needs_rebuild(particles_.position)) {
        neighbors_.build(particles_.position, particles_.radius, skin_, near_field_cutoff_);
        pair_force_.resize(neighbors_.size());
        pair_torque_.resize(neighbors_.size());
        pair_dissipative_.resize(neighbors_.size());
        // A carried-over history marks a pair that touched last step: it must be cleared
        // if the pair has separated since.
        pair_active_.resize(neighbors_.size());
        for (std::size_t k = 0; k < neighbors_.size(); ++k)
          pair_active_[k] = !neighbors_.history()[k].isZero(0.0);
        build_pair_coefficients();
        build_wall_candidates();
      }
      break;
    case Stage::body_loads:
      compute_body_loads();
      break;
    case Stage::pair_forces:
      compute_pair_forces();
      break;
    case Stage::wall_loads:
      compute_wall_loads();
      break;
    case Stage::closing_kick:
      kick_half_with_drag(particles_, dt_, def_.drag, def_.fluid_velocity, 0, n);
      last_power_ = load_power();
      dissipated_ -= 0.5 * dt_ * last_power_.nonelastic;
      wall_work_ += 0.5 * dt_ * last_power_.wall;
      break;
  }
  stage_seconds_[static_cast<int>(s)] += omp_get_wtime() - t0;
}

void World::pair_load(std::size_t k, const PairGap& g, Vec3& force, Vec3& torque,
                      Vec3& dissipative) {
  const ContactLawDef& law = def_.grain_grain;
  const std::uint32_t i = neighbors_.first(k), j = neighbors_.second(k);
  force = Vec3::Zero();
  torque = Vec3::Zero();
  dissipative = Vec3::Zero();
  const double dist = std::sqrt(g.dist2);
  if (g.contact) {
    const ParticleStore& p = particles_;
    const double ri = p.radius[i], rj = p.radius[j];
    const Vec3 &vi = p.velocity[i], &vj = p.velocity[j];
    const Vec3 &wi = p.angular_velocity[i], &wj = p.angular_velocity[j];
    const Vec3 n = g.d * (1.0 / dist);  // n_ij, Eq. (6)
    const double overlap = ri + rj - dist;
    const OverlapRoots roots = overlap_roots(overlap);
    const PairCoefficients& c = pair_coefficients_[k];
    const double fn =
        hertz_normal_force(c, overlap, roots, -(vj - vi).dot(n));  // Eq. (7), (10)
    const Vec3 vs = sliding_velocity(law.sliding_velocity, n, vi, wi, ri, vj, wj, rj);
    Vec3 ft;
    if (law.tangential == TangentialLaw::stick_slip) {
      Vec3& h = neighbors_.history()[k];
      const TangentialResult r = stick_slip_friction(n, vs, fn, c, roots, h, dt_);
      ft = r.force;
      h = r.history;
    } else {
      ContactKinematics kin;
      kin.sliding_velocity = vs;
      kin.tangential_mass = c.tangential_mass;
      ft = sliding_friction(kin, fn, c.friction, dt_);  // Eq. (13)-(14)
    }
    force = ft - fn * n;
    dissipative = ft - (fn - c.kn * overlap * roots.half) * n;
    torque = n.cross(ft);  // Eq. (16) without the lever arm r_i
  }
  if (g.near) force += near_field_force(dist, law.near_field) / dist * g.d;  // Eq. (5)
}

void World::compute_body_loads() {
  ParticleStore& p = particles_;
  const std::size_t n = p.size();
  detail::parallel_for(0, n, [&](std::size_t i) {
    p.force[i] = gravity_force(p.mass[i], def_.gravity) + external_force_[i];
    p.moment[i] = external_moment_[i];
    dissipative_force_[i] = Vec3::Zero();
  });
}

// Both paths add, to each particle, its pairs in ascending pair order (pairs where it is the
// second particle come first: they belong to rows of lower indices), so they agree to the bit.
void World::compute_pair_forces() {
  ParticleStore& p = particles_;
  const std::size_t np = neighbors_.size(), n = p.size();
  const double near2 = near_field_cutoff_ * near_field_cutoff_;
  if (omp_get_max_threads() == 1 || np <= detail::min_parallel_items) {
    // One thread: first list the interacting pairs (no branch on the test, which is about
    // as often true as false), then apply each to both particles at once, no per-pair storage.
    // Raw pointers: the byte stores to pair_active_ may alias any member, which would make
    // the compiler reload every vector's data pointer on every pair.
    interacting_.resize(np);
    std::uint32_t* list = interacting_.data();
    unsigned char* active = pair_active_.data();
    Vec3* history = neighbors_.history().data();
    const std::uint32_t* first = neighbors_.firsts().data();
    const std::uint32_t* second = neighbors_.seconds().data();
    const Vec3* x = p.position.data();
    const double* r = p.radius.data();
    Vec3* f = p.force.data();
    Vec3* m = p.moment.data();
    Vec3* fd = dissipative_force_.data();
    std::size_t count = 0;
    for (std::size_t k = 0; k < np; ++k) {
      const PairGap g = PairGap::of(x, r, first[k], second[k], near2);
      g.note(active[k], history[k]);
      list[count] = static_cast<std::uint32_t>(k);
      count += g.interacts() ? 1 : 0;
    }
    Vec3 force, torque, dissipative;
    for (std::size_t q = 0; q < count; ++q) {
      const std::uint32_t k = list[q];
      const std::uint32_t i = first[k], j = second[k];
      pair_load(k, PairGap::of(x, r, i, j, near2), force, torque, dissipative);
      f[i] += force;
      m[i] += r[i] * torque;
      fd[i] += dissipative;
      f[j] -= force;
      m[j] += r[j] * torque;
      fd[j] -= dissipative;
    }
    return;
  }
  // Threads: every pair stores its result, then every particle gathers its own.
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < np; ++k) {
      const PairGap g = PairGap::of(p.position.data(), p.radius.data(), neighbors_.first(k),
                                    neighbors_.second(k), near2);
      g.note(pair_active_[k], neighbors_.history()[k]);
      if (g.interacts()) pair_load(k, g, pair_force_[k], pair_torque_[k], pair_dissipative_[k]);
    }
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 f = p.force[i], m = p.moment[i], fd = dissipative_force_[i];
      const double ri = p.radius[i];
      for (std::uint32_t k : neighbors_.incoming(i)) {
        if (!pair_active_[k]) continue;
        f -= pair_force_[k];
        m += ri * pair_torque_[k];
        fd -= pair_dissipative_[k];
      }
      for (std::uint32_t k = neighbors_.row_begin(i); k < neighbors_.row_begin(i + 1); ++k) {
        if (!pair_active_[k]) continue;
        f += pair_force_[k];
        m += ri * pair_torque_[k];
        fd += pair_dissipative_[k];
      }
      p.force[i] = f;
      p.moment[i] = m;
      dissipative_force_[i] = fd;
    }
  }
}

void World::compute_wall_loads() {
  ParticleStore& p = particles_;
  const ContactLawDef& law = def_.grain_wall;
  const bool stick_slip = law.tangential == TangentialLaw::stick_slip;
  const std::size_t nw = walls_.size();
  // Wall placement at the time the positions refer to.
  for (std::size_t w = 0; w < nw; ++w) {
    wall_velocity_[w] = wall_velocity(walls_[w].motion, position_time_);
    wall_point_[w] = walls_[w].point + wall_offset(walls_[w].motion, position_time_);
  }
  const std::size_t nc = wall_particles_.size();
  detail::parallel_for(0, nc, [&](std::size_t q) {
    const std::size_t i = wall_particles_[q];
    Vec3 f = p.force[i], m = p.moment[i], fd = dissipative_force_[i];
    double wall_dissipative = 0.0, wall = 0.0;  // powers at the walls' velocities [W]
    const double ri = p.radius[i];
    for (std::uint32_t c = wall_candidate_row_[i]; c < wall_candidate_row_[i + 1]; ++c) {
      const std::size_t w = wall_candidates_[c];
      const double gap = (p.position[i] - wall_point_[w]).dot(walls_[w].normal);
      unsigned char& touching = wall_touching_[i * nw + w];
      if (gap >= ri) {
        if (touching) wall_history_[i * nw + w] = Vec3::Zero();  // dropped on separation
        touching = 0;
        continue;
      }
      touching = 1;
      const PairCoefficients& k = wall_coefficients_[c];
      const Vec3 normal = -walls_[w].normal;  // from the particle towards the wall
      const double overlap = ri - gap;
      const OverlapRoots roots = overlap_roots(overlap);
      const double fn = hertz_normal_force(k, overlap, roots,
                                           -(wall_velocity_[w] - p.velocity[i]).dot(normal));
      const Vec3 vs = sliding_velocity(law.sliding_velocity, normal, p.velocity[i],
                                       p.angular_velocity[i], ri, wall_velocity_[w],
                                       Vec3::Zero(), 0.0);
      Vec3 ft;
      if (stick_slip) {
        Vec3& h = wall_history_[i * nw + w];
        const TangentialResult r = stick_slip_friction(normal, vs, fn, k, roots, h, dt_);
        ft = r.force;
        h = r.history;
      } else {
        ContactKinematics kin;
        kin.sliding_velocity = vs;
        kin.tangential_mass = k.tangential_mass;
        ft = sliding_friction(kin, fn, k.friction, dt_);
      }
      const Vec3 load = ft - fn * normal;
      const Vec3 nonelastic = ft - (fn - k.kn * overlap * roots.half) * normal;
      f += load;
      m += ri * normal.cross(ft);
      fd += nonelastic;
      wall_dissipative += nonelastic.dot(wall_velocity_[w]);
      wall += load.dot(wall_velocity_[w]);
    }
    p.force[i] = f;
    p.moment[i] = m;
    dissipative_force_[i] = fd;
    wall_dissipative_power_[i] = wall_dissipative;
    wall_power_[i] = wall;
  });
}

// The power of the non-elastic loads on the grains, relative to the walls they touch:
// sum f_d . v + m . omega (every contact moment comes from friction) - f_d,wall . v_wall.
World::LoadPower World::load_power() const {
  const ParticleStore& p = particles_;
  LoadPower power;
  for (std::size_t i = 0; i < p.size(); ++i)
    power.nonelastic += dissipative_force_[i].dot(p.velocity[i]) +
                         (p.moment[i] - external_moment_[i]).dot(p.angular_velocity[i]);
  for (std::uint32_t i : wall_particles_) {
    power.nonelastic -= wall_dissipative_power_[i];
    power.wall += wall_power_[i];
  }
  return power;
}

double World::kinetic_energy() const {
  const ParticleStore& p = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm() +
         0.5 / p.inv_inertia[i] * p.angular_velocity[i].squaredNorm();
  return e;
}

double World::potential_energy() const {
  const ParticleStore& p = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) e -= p.mass[i] * def_.gravity.dot(p.position[i]);
  return e;
}

double World::contact_energy() const {
  const ParticleStore& p = particles_;
  double e = 0.0;
  for (std::size_t k = 0; k < neighbors_.size(); ++k) {
    const std::uint32_t i = neighbors_.first(k), j = neighbors_.second(k);
    const double overlap = p.radius[i] + p.radius[j] - (p.position[j] - p.position[i]).norm();
    if (overlap > 0.0)
      e += hertz_energy(grain_pair(p.radius[i], p.mass[i], p.material[i], p.radius[j], p.mass[j],
                                   p.material[j]),
                        overlap);
  }
  for (std::size_t w = 0; w < walls_.size(); ++w)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double overlap = p.radius[i] - plane_distance(walls_[w], p.position[i], time_);
      if (overlap > 0.0) e += hertz_energy(grain_wall(i, w), overlap);
    }
  return e;
}

Vec3 World::linear_momentum() const {
  Vec3 q = Vec3::Zero();
  for (std::size_t i = 0; i < particles_.size(); ++i)
    q += particles_.mass[i] * particles_.velocity[i];
  return q;
}

std::size_t World::pair_contacts() const {
  const ParticleStore& p = particles_;
  std::size_t c = 0;
  for (std::size_t k = 0; k < neighbors_.size(); ++k) {
    const std::uint32_t i = neighbors_.first(k), j = neighbors_.second(k);
    const double s = p.radius[i] + p.radius[j];
    if ((p.position[j] - p.position[i]).squaredNorm() < s * s) ++c;
  }
  return c;
}

std::size_t World::wall_contacts() const {
  std::size_t c = 0;
  for (const PlaneWall& w : walls_)
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (plane_distance(w, particles_.position[i], time_) < particles_.radius[i]) ++c;
  return c;
}

}  // namespace psy
