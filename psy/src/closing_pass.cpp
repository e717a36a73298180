// The closing kick's pass over the grains (World::load_power) and what a host reads from it:
// the powers of the energy ledger, and with World::keep_step_sums the step sums (kinetic,
// potential, velocity-Verlet's shadow term, the health flag) in the same pass.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "parallel.hpp"
#include "psy/integrator.hpp"
#include "psy/state_check.hpp"
#include "psy/world.hpp"

namespace psy {

namespace {
constexpr std::size_t kChunk = 1024;  // grains per partial sum: the same for any thread count
}

// One chunk of load_power: the kick (half_dt > 0), the power sum, and the step sums of the
// kicked state. Pass health: a superset of find_runaway_particle()'s grains (|v| dt near r;
// a non-finite velocity or angular velocity, which a non-finite load or position makes). Pass
// energies: besides, the terms of potential_energy() and verlet_shadow_term() as they form
// them and kinetic_energy()'s with j = 2/5 m r^2 (particle_store.cpp) for 1/(1/j), whose sums
// are not finite where a term is not. Ghosts (a world of a decomposition): kicked, but left
// out of the power and the sums (their owners book them).
template <bool Spin, World::SumsPass Pass, bool Ghosts>
double World::power_chunk(std::size_t begin, std::size_t end, double half_dt, StepSums& sums) {
  ParticleStore& p = particles_;
  const Vec3* fd = dissipative_force_.data();
  Vec3* v = p.velocity.data();
  const Vec3* m = p.moment.data();
  const Vec3* me = external_moment_.data();
  Vec3* w = p.angular_velocity.data();
  const Vec3* f = p.force.data();
  const Vec3* x = p.position.data();
  const double* mass = p.mass.data();
  const double* radius = p.radius.data();
  const double* inv_mass = p.inv_mass.data();
  const double* inv_inertia = p.inv_inertia.data();
  const unsigned char* ghost = ghost_.data();
  const bool kick = half_dt > 0.0;
  // Locals: through the stores to v and w the compiler would reload members every grain.
  const bool external = external_loads_;
  const Vec3 g = def_.gravity;
  const double dt2 = dt_ * dt_;
  // |v| dt <= r tested squared, with a margin far above the rounding of either form: a grain
  // near the limit is left to the exact test of find_runaway_particle.
  constexpr double margin = 1.0 - 1e-12;
  double sum = 0.0, kinetic = 0.0, potential = 0.0, shadow = 0.0;
  bool suspect = false;
  for (std::size_t i = begin; i < end; ++i) {
    if constexpr (Spin) {
      if (kick) kick_particle(v[i], w[i], f[i], m[i], half_dt, inv_mass[i], inv_inertia[i]);
    } else {  // no moments: only the translation (m . omega is 0)
      if (kick) v[i] += half_dt * inv_mass[i] * f[i];
    }
    if constexpr (Ghosts) {
      if (ghost[i]) continue;
    }
    if constexpr (Spin) {
      // m - 0 is m to the bit: without external moments they are not read.
      sum += fd[i].dot(v[i]) + (external ? Vec3(m[i] - me[i]) : m[i]).dot(w[i]);
    } else {
      sum += fd[i].dot(v[i]);
    }
    if constexpr (Pass != SumsPass::none) {
      const double v2 = v[i].squaredNorm(), r2 = radius[i] * radius[i];
      suspect |= !(v2 * dt2 <= margin * r2);
      if constexpr (Pass == SumsPass::energies) {
        kinetic += mass[i] * (v2 + 0.4 * r2 * w[i].squaredNorm());  // j = 2/5 m r^2: no division
        potential -= mass[i] * g.dot(x[i]);
        shadow += f[i].squaredNorm() * inv_mass[i] + m[i].squaredNorm() * inv_inertia[i];
      } else if constexpr (Spin) {
        suspect |= !std::isfinite(w[i].sum());
      }
    }
  }
  if constexpr (Pass != SumsPass::none) sums = {0.5 * kinetic, potential, shadow, suspect};
  return sum;
}

// The power of the non-elastic loads on the grains, relative to the walls they touch:
// sum f_d . v + m . omega (every contact moment comes from friction) - f_d,wall . v_wall.
// half_dt > 0: the closing kick in the same pass (no drag), which sees the same
// velocities and sums the same terms in the same order as the kick and load_power(0) apart.
World::LoadPower World::load_power(double half_dt) {
  // Partial sums over fixed chunks of grains, added in order: the same for any thread count
  // (one chunk up to 1024 grains: the plain sum).
  const std::size_t n = particles_.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  power_parts_.resize(chunks);
  // The step being closed is number steps_ + 1.
  const SumsPass pass = !keep_sums_                          ? SumsPass::none
                        : (steps_ + 1) % sums_every_ == 0 ? SumsPass::energies
                                                             : SumsPass::health;
  last_pass_ = pass;
  if (keep_sums_) sum_parts_.resize(chunks);
  // power_chunk<Spin, Pass, Ghosts>, indexed so; ghosts: a world of a decomposition
  using Chunk = double (World::*)(std::size_t, std::size_t, double, StepSums&);
  using P = SumsPass;
  static constexpr Chunk kChunks[2][3][2] = {
      {{&World::power_chunk<false, P::none, false>, &World::power_chunk<false, P::none, true>},
       {&World::power_chunk<false, P::health, false>, &World::power_chunk<false, P::health, true>},
       {&World::power_chunk<false, P::energies, false>, &World::power_chunk<false, P::energies, true>}},
      {{&World::power_chunk<true, P::none, false>, &World::power_chunk<true, P::none, true>},
       {&World::power_chunk<true, P::health, false>, &World::power_chunk<true, P::health, true>},
       {&World::power_chunk<true, P::energies, false>, &World::power_chunk<true, P::energies, true>}}};
  const Chunk chunk = kChunks[spin_free_ ? 0 : 1][static_cast<int>(pass)][ghost_.empty() ? 0 : 1];
  detail::parallel_chunks(n, kChunk, [&](std::size_t c) {
    const std::size_t begin = c * kChunk, end = std::min(n, begin + kChunk);
    StepSums unused;
    StepSums& s = keep_sums_ ? sum_parts_[c] : unused;
    power_parts_[c] = (this->*chunk)(begin, end, half_dt, s);
  });
  LoadPower power;
  for (double part : power_parts_) power.nonelastic += part;
  add_wall_power(power);
  if (keep_sums_) {
    sums_ = StepSums{};
    double shadow = 0.0;
    for (const StepSums& s : sum_parts_) {
      sums_.kinetic += s.kinetic;
      sums_.potential += s.potential;
      shadow += s.verlet_shadow;
      sums_.suspect = sums_.suspect || s.suspect;
    }
    sums_.verlet_shadow = 0.125 * dt_ * dt_ * shadow;
    sums_.suspect = sums_.suspect || !std::isfinite(sums_.kinetic) || !std::isfinite(sums_.potential) ||
                    !std::isfinite(sums_.verlet_shadow);
  }
  return power;
}

void World::add_wall_power(LoadPower& power) const {
  for (std::uint32_t i : wall_particles_) {
    if (!ghost_.empty() && ghost_[i]) continue;  // its owner books it
    power.nonelastic -= wall_dissipative_power_[i];
    power.wall += wall_power_[i];
  }
}

void World::keep_step_sums(bool on, long energies_every) {
  if (energies_every < 1) throw std::invalid_argument("psy::World::keep_step_sums: energies_every must be >= 1");
  keep_sums_ = on;
  sums_every_ = energies_every;
  sums_version_ = health_version_ = -1;  // from the next step on
}

std::optional<World::StepSums> World::step_sums() const {
  if (!keep_sums_ || sums_version_ != state_version_) return std::nullopt;
  return sums_;
}

std::optional<std::string> World::runaway_particle() const {
  if (keep_sums_ && health_version_ == state_version_ && !sums_.suspect) return std::nullopt;
  // grains named by id: in spatial order, or a world of a decomposition (the two exclude each other)
  const std::vector<std::uint32_t>& ids = global_id_.empty() ? stable_id_ : global_id_;
  return find_runaway_particle(particles_, dt_, ids);
}

}  // namespace psy
