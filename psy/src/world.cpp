#include "psy/world.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "body_forces.hpp"
#include "psy/contact_laws.hpp"
#include "psy/integrator.hpp"
#include "pair_law.hpp"
#include "contact_batch.hpp"
#include "pair_collect.hpp"
#include "pair_blocks.hpp"
#include "parallel.hpp"
#include "psy/step_limits.hpp"
#include "skin_choice.hpp"

namespace psy {

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::opening_kick: return "opening_kick";
    case Stage::drift: return "drift";
    case Stage::neighbours: return "neighbours";
    case Stage::body_loads: return "body_loads";
    case Stage::pair_forces: return "pair_forces";
    case Stage::wall_loads: return "wall_loads";
    case Stage::sleep: return "sleep";
    case Stage::closing_kick: return "closing_kick";
  }
  return "?";
}

World::World(const SceneDef& def) : World(resolve_scene(def)) {}

World::World(ResolvedScene scene)
    : def_(std::move(scene.def)), dt_reason_(std::move(scene.dt_reason)), impact_(std::move(scene.impact)) {
  dt_ = def_.dt;
  if (!(dt_ > 0.0) || def_.generate)
    throw std::invalid_argument("psy::World: the scene is not resolved (resolve_scene)");

  double r_sum = 0.0;
  for (const ParticleDef& p : def_.particles) {
    particles_.add(p.position, p.velocity, p.angular_velocity, p.radius,
                   def_.materials.at(p.material).density, p.material);
    r_sum += p.radius;
    r_max_ = std::max(r_max_, p.radius);
  }
  const std::size_t n = particles_.size();
  r_mean_ = n > 0 ? r_sum / static_cast<double>(n) : 0.0;
  choose_spatial_order();
  // Automatic: the first list is built with the smallest skin, whose counts then choose it.
  auto_skin_ = !(def_.neighbor_skin > 0.0) && n > 0;
  skin_ = auto_skin_ ? detail::skin_min_radii * r_mean_ : def_.neighbor_skin;
  near_field_cutoff_ = def_.grain_grain.near_field.cutoff;
  walls_ = expand_walls(def_.walls);
  if (walls_.size() > 65535) throw std::invalid_argument("psy::World: more than 65535 wall planes");
  build_material_tables();
  // No friction anywhere: no contact exerts a moment (Eq. 5, 7-12 are central), so omega is
  // constant until a host sets a moment (set_external_loads).
  spin_free_ = true;
  for (const PairMaterial& m : grain_materials_) spin_free_ = spin_free_ && m.friction == 0.0;
  for (const PairMaterial& m : wall_materials_) spin_free_ = spin_free_ && m.friction == 0.0;
  // Grains of one radius, mass and material (and planes of one material): every contact has
  // the same constants, written once into the batches instead of per contact.
  uniform_pairs_ = n > 0;
  for (std::size_t i = 0; i < n; ++i)
    uniform_pairs_ = uniform_pairs_ && particles_.radius[i] == particles_.radius[0] &&
                     particles_.mass[i] == particles_.mass[0] &&
                     particles_.inv_inertia[i] == particles_.inv_inertia[0] &&
                     particles_.material[i] == particles_.material[0];
  uniform_walls_ = uniform_pairs_;
  for (std::size_t w = 0; w < walls_.size() && uniform_walls_; ++w) {
    const PairMaterial& a = wall_materials_[w * def_.materials.size() + particles_.material[0]];
    const PairMaterial& b = wall_materials_[particles_.material[0]];
    uniform_walls_ = a.modulus == b.modulus && a.shear_modulus == b.shear_modulus &&
                     a.damping_ratio == b.damping_ratio && a.friction == b.friction;
  }
  external_force_.assign(n, Vec3::Zero());
  external_moment_.assign(n, Vec3::Zero());
  pair_blocks_ = std::make_unique<detail::PairBlocks>();
  wall_velocity_.resize(walls_.size());
  wall_point_.resize(walls_.size());
  dissipative_force_.assign(n, Vec3::Zero());
  wall_dissipative_power_.assign(n, 0.0);
  wall_power_.assign(n, 0.0);
  for (const PlaneWall& w : walls_) moving_walls_ = moving_walls_ || w.motion.type != MotionDef::Type::none;
  choose_sleep();

  run_stage(Stage::neighbours);
  if (auto_skin_) {
    const double first = skin_;
    skin_ = next_skin();
    if (skin_ != first) rebuild_lists();
    skin_reason_ = format_text(
        "Verlet skin automatic (no /neighbor/skin): %.3g mm = %.2f r_mean now, re-chosen at "
        "every rebuild within %.2g-%.2g r_mean (%.3g-%.3g mm) as the minimiser of the modelled "
        "pair tests plus rebuilds per step (psy/src/skin_choice.hpp) from the list's counts "
        "(%zu pairs listed now) and the fastest grain's displacement per step (%.3g mm now)",
        1e3 * skin_, skin_ / r_mean_, detail::skin_min_radii, detail::skin_max_radii,
        1e3 * detail::skin_min_radii * r_mean_, 1e3 * detail::skin_max_radii * r_mean_,
        neighbors_.size(), 1e3 * std::sqrt(max_velocity2()) * dt_);
  } else {
    skin_reason_ = n > 0 ? format_text("Verlet skin %.3g mm (%.2f r_mean) given in the case "
                                       "(/neighbor/skin)", 1e3 * skin_, skin_ / r_mean_)
                         : "no particles: no Verlet list";
  }
  skin_stats_ = {1.0, skin_, skin_, skin_};
  run_stage(Stage::body_loads);
  run_stage(Stage::pair_forces);
  run_stage(Stage::wall_loads);
  last_power_ = load_power(0.0);
  for (std::size_t i = 0; i < n; ++i)
    particles_.force[i] += drag_force(def_.drag, particles_.velocity[i], def_.fluid_velocity);
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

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
// Moving planes are candidates of every particle. The stick-slip history of a candidate that
// stays one is carried over (both rows list the planes in ascending order).
void World::build_wall_candidates() {
  const ParticleStore& p = particles_;
  const std::size_t n = p.size();
  std::swap(old_wall_row_, wall_candidate_row_);
  std::swap(old_wall_candidates_, wall_candidates_);
  std::swap(old_wall_history_, wall_history_);
  std::swap(old_wall_touching_, wall_touching_);
  const bool carry = old_wall_row_.size() == n + 1;
  wall_candidate_row_.assign(n + 1, 0);
  wall_candidates_.clear();
  wall_history_.clear();
  wall_touching_.clear();
  wall_particles_.clear();
  // plane_distance's offsets, once per plane (not per grain and plane).
  std::vector<Vec3>& offset = wall_offset_;
  offset.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) offset[w] = wall_offset(walls_[w].motion, position_time_);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t old = carry ? old_wall_row_[i] : 0;
    const std::uint32_t old_end = carry ? old_wall_row_[i + 1] : 0;
    const bool asleep = sleepers_ > 0 && asleep_[i];  // its static planes' loads are frozen
    for (std::size_t w = 0; w < walls_.size(); ++w)
      if (walls_[w].motion.type != MotionDef::Type::none ||
          (!asleep && (p.position[i] - walls_[w].point - offset[w]).dot(walls_[w].normal) <
                          p.radius[i] + skin_)) {
        while (old < old_end && old_wall_candidates_[old] < w) ++old;
        const bool kept = old < old_end && old_wall_candidates_[old] == w;
        wall_candidates_.push_back(static_cast<std::uint16_t>(w));
        wall_history_.push_back(kept ? old_wall_history_[old] : Vec3::Zero());
        wall_touching_.push_back(kept ? old_wall_touching_[old] : 0);
      }
    wall_candidate_row_[i + 1] = static_cast<std::uint32_t>(wall_candidates_.size());
    if (wall_candidate_row_[i + 1] > wall_candidate_row_[i])
      wall_particles_.push_back(static_cast<std::uint32_t>(i));
  }
}

void World::set_external_loads(std::span<const Vec3> forces, std::span<const Vec3> moments) {
  if (forces.size() != particles_.size() || moments.size() != particles_.size())
    throw std::invalid_argument("psy::World::set_external_loads: one load per particle expected");
  external_force_.assign(forces.begin(), forces.end());
  external_moment_.assign(moments.begin(), moments.end());
  for (std::size_t k = 0; k < stable_id_.size(); ++k) {  // ids to slots
    external_force_[k] = forces[stable_id_[k]];
    external_moment_[k] = moments[stable_id_[k]];
  }
  external_loads_ = true;
  for (std::size_t i = 0; spin_free_ && i < moments.size(); ++i) spin_free_ = moments[i].isZero(0.0);
  stop_spatial_order();
}

void World::set_applied_forces(std::span<const Vec3> forces) {
  if (mid_step_) throw std::logic_error("psy::World::set_applied_forces: a step is under way");
  const std::size_t n = particles_.size();
  if (!forces.empty() && forces.size() != n)
    throw std::invalid_argument("psy::World::set_applied_forces: one force per particle expected");
  if (applied_force_.empty() && forces.empty()) return;
  if (applied_force_.empty()) applied_force_.assign(n, Vec3::Zero());
  std::vector<std::uint32_t>& changed = sleep_woken_;  // sleepers whose applied force changes
  changed.clear();
  for (std::size_t k = 0; k < n; ++k) {  // ids to slots; the held loads take the difference
    const Vec3 f = forces.empty() ? Vec3::Zero() : forces[stable_id_.empty() ? k : stable_id_[k]];
    if (sleepers_ > 0 && asleep_[k]) {
      if (f != applied_force_[k]) rest_force_[k] += f - applied_force_[k], changed.push_back(static_cast<std::uint32_t>(k));
    } else {
      particles_.force[k] += f - applied_force_[k];
    }
    applied_force_[k] = f;
  }
  if (forces.empty()) applied_force_.clear();
  if (!changed.empty()) {
    const std::vector<std::uint32_t> slots = changed;
    wake(slots);
    awake_.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (!asleep_[i]) awake_.push_back(static_cast<std::uint32_t>(i));
  }
  ++state_version_;  // the forces the step sums' shadow term reads
}

std::vector<unsigned char> World::asleep() const {
  std::vector<unsigned char> out(asleep_.size());
  for (std::size_t k = 0; k < asleep_.size(); ++k) out[stable_id_.empty() ? k : stable_id_[k]] = asleep_[k];
  return out;
}

std::vector<Vec3> World::applied_forces() const {
  std::vector<Vec3> out(applied_force_.size());
  for (std::size_t k = 0; k < applied_force_.size(); ++k) out[stable_id_.empty() ? k : stable_id_[k]] = applied_force_[k];
  return out;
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
  begin_step();
  finish_stages();
}

void World::begin_step() {
  if (mid_step_) throw std::logic_error("psy::World::begin_step: the previous step is not finished");
  position_time_ = time_ + dt_;  // drift moves the positions to the end of the step
  run_stage(Stage::opening_kick);
  run_stage(Stage::drift);
  mid_step_ = true;
  ++state_version_;  // the drifted positions of a host mid-step
}

void World::finish_step(std::span<const Vec3> forces, std::span<const Vec3> moments) {
  if (!mid_step_) throw std::logic_error("psy::World::finish_step: begin_step() first");
  set_external_loads(forces, moments);
  finish_stages();
}

void World::finish_stages() {
  static_assert(step_stages[0] == Stage::opening_kick && step_stages[1] == Stage::drift);
  for (std::size_t k = 2; k < step_stages.size(); ++k) run_stage(step_stages[k]);
  mid_step_ = false;
  time_ += dt_;
  ++steps_;
  ++state_version_;
  // load_power took them at the closing kick (not the pass over the awake grains)
  if (keep_sums_ && sleepers_ == 0) {
    health_version_ = state_version_;
    if (last_pass_ == SumsPass::energies) sums_version_ = state_version_;
  }
}

void World::run_stage(Stage s) {
  const double t0 = omp_get_wtime();
  const std::size_t n = particles_.size();
  switch (s) {
    case Stage::opening_kick:
      if (sleepers_ > 0) kick_awake(0.5 * dt_);
      else kick_half(particles_, dt_, 0, n, !spin_free_);
      dissipated_ -= 0.5 * dt_ * last_power_.nonelastic;
      wall_work_ += 0.5 * dt_ * last_power_.wall;
      break;
    case Stage::drift:
      max_displacement2_ = sleepers_ > 0 ? drift_awake()
                                         : drift_positions(particles_, dt_, neighbors_.build_positions(), 0, n);
      if (!applied_force_.empty()) {  // in slot order on one thread: the same bits for any count
        double power = 0.0;
        for (std::size_t i = 0; i < n; ++i) power += applied_force_[i].dot(particles_.velocity[i]);
        applied_work_ += dt_ * power;
      }
      if (def_.track_orientation) rotate(particles_, dt_, 0, n);
      break;
    case Stage::neighbours:
      if (neighbors_.needs_rebuild(max_displacement2_, n) || sleep_changed_) {
        if (auto_skin_ && neighbors_.builds() > 0) {
          skin_ = next_skin();
          skin_stats_[0] += 1.0, skin_stats_[1] += skin_;
          skin_stats_[2] = std::min(skin_stats_[2], skin_), skin_stats_[3] = std::max(skin_stats_[3], skin_);
        }
        if (spatial_order_due()) apply_spatial_order();
        rebuild_lists();
      }
      break;
    case Stage::body_loads:
      if (sleepers_ > 0) body_loads_awake();
      else compute_body_loads();
      break;
    case Stage::pair_forces: compute_pair_forces(); break;
    case Stage::wall_loads: compute_wall_loads(); break;
    case Stage::sleep: run_sleep_stage(); break;
    case Stage::closing_kick:
      if (sleepers_ > 0) {
        last_power_ = {closing_kick_awake(0.5 * dt_), 0.0};
        add_wall_power(last_power_);
      } else if (def_.drag == 0.0) {
        last_power_ = load_power(0.5 * dt_);
      } else {
        kick_half_with_drag(particles_, dt_, def_.drag, def_.fluid_velocity, 0, n, !spin_free_);
        last_power_ = load_power(0.0);
      }
      dissipated_ -= 0.5 * dt_ * last_power_.nonelastic;
      wall_work_ += 0.5 * dt_ * last_power_.wall;
      break;
  }
  stage_seconds_[static_cast<int>(s)] += omp_get_wtime() - t0;
}

void World::rebuild_lists() {
  neighbors_.build(particles_.position, particles_.radius, skin_, near_field_cutoff_,
                   sleepers_ > 0 ? std::span<const unsigned char>(asleep_) : std::span<const unsigned char>{});
  built_at_step_ = steps_;
  pair_blocks_->clear();
  // A carried-over history marks a pair that touched last step: it must be cleared
  // if the pair has separated since.
  pair_active_.resize(neighbors_.size());
  for (std::size_t k = 0; k < neighbors_.size(); ++k)
    pair_active_[k] = neighbors_.history()[k].isZero(0.0)
                          ? 0
                          : detail::pair_touching | detail::pair_interacting;
  build_wall_candidates();
  list_sleep_boundary();
}

double World::max_velocity2() const {
  const Vec3* v = particles_.velocity.data();
  return detail::parallel_ranges_max(0, particles_.size(), [&](std::size_t b, std::size_t e) {
    double m = 0.0;
    for (std::size_t i = b; i < e; ++i) m = std::max(m, v[i].squaredNorm());
    return m;
  });
}

double World::next_skin() const {
  detail::SkinCounts c;
  c.grains = particles_.size();
  c.planes = walls_.size();
  c.r_mean = r_mean_, c.r_max = r_max_, c.near_field_cutoff = near_field_cutoff_;
  c.skin = neighbors_.skin();
  c.pairs = neighbors_.size();
  c.candidates = neighbors_.candidates();
  // over the list's life (its largest displacement, reached now) and at the current velocities
  const long life = steps_ - built_at_step_;
  const double lived = life > 0 ? std::sqrt(max_displacement2_) / static_cast<double>(life) : 0.0;
  c.displacement = std::max(lived, std::sqrt(max_velocity2()) * dt_);
  return detail::choose_skin(c);
}

std::string World::neighbor_summary() const {
  const long builds = neighbors_.builds();
  std::string line = format_text("neighbour list: %ld builds in %ld steps (one per %.3g steps)",
                                 builds, steps_, builds > 0 ? static_cast<double>(steps_) / builds : 0.0);
  if (auto_skin_)
    line += format_text(", automatic skin %.3g-%.3g mm (%.2f-%.2f r_mean), mean %.3g mm over %.0f choices",
                        1e3 * skin_stats_[2], 1e3 * skin_stats_[3], skin_stats_[2] / r_mean_,
                        skin_stats_[3] / r_mean_, 1e3 * skin_stats_[1] / skin_stats_[0], skin_stats_[0]);
  else
    line += format_text(", skin %.3g mm", 1e3 * skin_);
  return line;
}

void World::compute_body_loads() {
  ParticleStore& p = particles_;
  const Vec3 g = def_.gravity;
  detail::parallel_ranges(0, p.size(), [&](std::size_t b, std::size_t e) {
    Vec3* f = p.force.data();
    Vec3* m = p.moment.data();
    Vec3* fd = dissipative_force_.data();
    const double* mass = p.mass.data();
    const Vec3* fe = external_force_.data();
    const Vec3* me = external_moment_.data();
    const Vec3* fa = applied_force_.empty() ? nullptr : applied_force_.data();
    if (external_loads_) {
      for (std::size_t i = b; i < e; ++i) {
        f[i] = gravity_force(mass[i], g) + fe[i];
        m[i] = me[i];
        fd[i] = Vec3::Zero();
      }
    } else {  // the same without reading the zeros
      for (std::size_t i = b; i < e; ++i) {
        f[i] = gravity_force(mass[i], g);
        m[i] = Vec3::Zero();
        fd[i] = Vec3::Zero();
      }
    }
    if (fa)
      for (std::size_t i = b; i < e; ++i) f[i] += fa[i];
  });
}

// Pairs are listed in batches (contact_batch.hpp): a pass over the pair list finds the
// interacting pairs and keeps their separation, the laws run over the batch, and the loads go
// to both particles in ascending pair order. With threads each particle still gets its pairs
// in that order (pair_blocks.hpp), so one thread and several agree to the bit.
// Raw pointers: the byte stores to pair_active_ may alias any member, which would make the
// compiler reload every vector's data pointer on every pair.
template <bool Halo>
std::size_t World::fill_pair_batch(std::size_t k, std::size_t end, std::uint32_t second_end,
                                   detail::ContactBatch& b) {
  constexpr int group = detail::pair_state_group;  // pairs tested at once
  const double near2 = near_field_cutoff_ * near_field_cutoff_;
  unsigned char* state = pair_active_.data();
  Vec3* history = neighbors_.history().data();
  const std::uint32_t* first = neighbors_.firsts().data();
  const std::uint32_t* second = neighbors_.seconds().data();
  const std::uint32_t* halo = pair_blocks_->halo.data();
  const double* x = particles_.position.data()->data();
  const double* r = particles_.radius.data();
  const double touch = uniform_pairs_ ? 2.0 * particles_.radius[0] : 0.0;
  const Vec3* v = particles_.velocity.data();
  const Vec3* w = particles_.angular_velocity.data();
  const bool prefetch = pair_prefetch_;
  std::uint32_t listed_first[group], listed_second[group];
  int c = 0;
  while (k < end && c <= detail::contact_batch_size - group) {
    const int g = static_cast<int>(std::min<std::size_t>(group, end - k));
    detail::PairGroup pairs{first + k, second + k, nullptr, k, g, second_end};
    if constexpr (Halo) {
      for (int t = 0; t < g; ++t)
        listed_first[t] = first[halo[k + t]], listed_second[t] = second[halo[k + t]];
      pairs = {listed_first, listed_second, halo, k, g, ~std::uint32_t{0}};
    } else if (prefetch) {  // the next group's second positions, for its test
      const std::size_t ahead = std::min<std::size_t>(end, k + 2 * group);
      for (std::size_t a = k + group; a < ahead; ++a) __builtin_prefetch(x + 3 * second[a]);
    }
    const int c_group = c;
    c = detail::collect_pairs(pairs, x, r, touch, near2, state, history, b, c);
    k += g;
    // The velocities of this group's second particles, gathered once the batch is full: in a
    // bed larger than the cache they come from memory at random.
    if (prefetch)
      for (int q = c_group; q < c; ++q) {
        const std::uint32_t j = b.j[q];
        __builtin_prefetch(v + j), __builtin_prefetch(w + j);
      }
  }
  b.count = c;
  return k;
}

// The per-contact constants of pair (i, j) into slot q: radii, masses, material pair, m_t.
void World::pair_constants(detail::ContactBatch& b, int q, std::uint32_t i,
                           std::uint32_t j) const {
  const ParticleStore& p = particles_;
  const ContactLawDef& law = def_.grain_grain;
  b.touch[q] = p.radius[i] + p.radius[j];
  b.mass_i[q] = p.mass[i], b.mass_j[q] = p.mass[j];
  b.radius_i[q] = p.radius[i], b.radius_j[q] = p.radius[j];
  const PairMaterial& m = grain_materials_[p.material[i] * def_.materials.size() + p.material[j]];
  b.modulus[q] = m.modulus, b.shear_modulus[q] = m.shear_modulus;
  b.damping_ratio[q] = m.damping_ratio, b.friction[q] = m.friction;
  b.touching[q] = 1.0;
  // 1/m_t = 1/m_i + 1/m_j (+ r^2/j of each sphere when the contact point slides).
  double inv_mt = p.inv_mass[i] + p.inv_mass[j];
  if (law.sliding_velocity == SlidingVelocity::contact_point)
    inv_mt += p.radius[i] * p.radius[i] * p.inv_inertia[i] +
              p.radius[j] * p.radius[j] * p.inv_inertia[j];
  b.inv_mt[q] = inv_mt;
}

// The same for particle i and plane w.
void World::wall_constants(detail::ContactBatch& b, int q, std::uint32_t i,
                           std::uint32_t w) const {
  const ParticleStore& p = particles_;
  b.mass_i[q] = p.mass[i], b.radius_i[q] = p.radius[i];
  const PairMaterial& m = wall_materials_[w * def_.materials.size() + p.material[i]];
  b.modulus[q] = m.modulus, b.shear_modulus[q] = m.shear_modulus;
  b.damping_ratio[q] = m.damping_ratio, b.friction[q] = m.friction;
  // m_t: the grain's mass, or with the contact point's rotation 1/(1/m + r^2/j).
  const bool contact_point = def_.grain_wall.sliding_velocity == SlidingVelocity::contact_point;
  b.inv_mt[q] = p.inv_mass[i] + (contact_point ? p.radius[i] * p.radius[i] * p.inv_inertia[i]
                                               : 0.0);
}

void World::prepare_batches() {
  const std::size_t threads = static_cast<std::size_t>(omp_get_max_threads());
  if (batches_.size() >= threads) return;
  batches_.resize(threads);
  wall_batches_.resize(threads);
  for (std::size_t t = 0; t < threads; ++t)
    for (int q = 0; q < detail::contact_batch_size && particles_.size() > 0; ++q) {
      if (uniform_pairs_) pair_constants(batches_[t], q, 0, 0);
      if (uniform_walls_ && !walls_.empty()) wall_constants(wall_batches_[t], q, 0, 0);
    }
  // One set of coefficients for every contact: formed once, not per contact.
  for (std::size_t t = 0; t < threads && particles_.size() > 0; ++t) {
    if (uniform_pairs_)
      detail::form_coefficients(batches_[t], detail::ContactKind::grain_pair,
                                def_.grain_grain.tangential, detail::contact_batch_size);
    if (uniform_walls_ && !walls_.empty())
      detail::form_coefficients(wall_batches_[t], detail::ContactKind::plane,
                                def_.grain_wall.tangential, detail::contact_batch_size);
  }
}

void World::evaluate_pair_batch(detail::ContactBatch& b) {
  const ContactLawDef& law = def_.grain_grain;
  const Vec3* history = neighbors_.history().data();
  const unsigned char* state = pair_active_.data();
  const Vec3* v = particles_.velocity.data();
  const Vec3* w = particles_.angular_velocity.data();
  const double* r = particles_.radius.data();
  const bool near_field = near_field_cutoff_ > 0.0;
  Vec3* f = particles_.force.data();
  Vec3* m = particles_.moment.data();
  Vec3* fd = dissipative_force_.data();
  const bool prefetch = pair_prefetch_;
  for (int q = 0; q < b.count; ++q) {
    const std::uint32_t k = b.pair[q], i = b.i[q], j = b.j[q];
    if (prefetch) {  // the loads of j, added to after the kernel (see fill_pair_batch)
      __builtin_prefetch(f + j, 1), __builtin_prefetch(m + j, 1), __builtin_prefetch(fd + j, 1);
    }
    const Vec3 dv = v[j] - v[i];
    const Vec3 spin = r[j] * w[j] + r[i] * w[i];
    b.vx[q] = dv.x(), b.vy[q] = dv.y(), b.vz[q] = dv.z();
    b.sx[q] = spin.x(), b.sy[q] = spin.y(), b.sz[q] = spin.z();
    const Vec3& h = history[k];
    b.hx[q] = h.x(), b.hy[q] = h.y(), b.hz[q] = h.z();
  }
  if (!uniform_pairs_) {
    for (int q = 0; q < b.count; ++q) pair_constants(b, q, b.i[q], b.j[q]);
    detail::form_coefficients(b, detail::ContactKind::grain_pair, law.tangential, b.count);
  }
  if (near_field)  // only then may a listed pair interact without touching
    for (int q = 0; q < b.count; ++q) b.touching[q] = (state[b.pair[q]] & detail::pair_touching) != 0;
  detail::evaluate_contacts(b, detail::ContactKind::grain_pair, law, dt_);
  if (!(near_field_cutoff_ > 0.0)) return;
  const double near2 = near_field_cutoff_ * near_field_cutoff_;
  for (int q = 0; q < b.count; ++q) {
    if (!(b.gap[q] < near2)) continue;
    const double dist = std::sqrt(b.gap[q]);
    const double f = near_field_force(dist, law.near_field) / dist;  // Eq. (5)
    b.fx[q] += f * b.dx[q], b.fy[q] += f * b.dy[q], b.fz[q] += f * b.dz[q];
  }
}

void World::apply_pair_batch(const detail::ContactBatch& b) {
  ParticleStore& p = particles_;
  Vec3* f = p.force.data();
  Vec3* m = p.moment.data();
  Vec3* fd = dissipative_force_.data();
  Vec3* history = neighbors_.history().data();
  const bool stick_slip = def_.grain_grain.tangential == TangentialLaw::stick_slip;
  for (int q = 0; q < b.count; ++q) {
    const std::uint32_t i = b.i[q], j = b.j[q];
    const Vec3 force(b.fx[q], b.fy[q], b.fz[q]), nonelastic(b.ex[q], b.ey[q], b.ez[q]);
    f[i] += force;
    m[i] += Vec3(b.tx[q], b.ty[q], b.tz[q]);
    fd[i] += nonelastic;
    f[j] -= force;
    m[j] += Vec3(b.ux[q], b.uy[q], b.uz[q]);
    fd[j] -= nonelastic;
    if (stick_slip) history[b.pair[q]] = Vec3(b.hx[q], b.hy[q], b.hz[q]);
  }
}

void World::store_halo_batch(const detail::ContactBatch& b) {
  detail::PairBlocks& blocks = *pair_blocks_;
  Vec3* history = neighbors_.history().data();
  const bool stick_slip = def_.grain_grain.tangential == TangentialLaw::stick_slip;
  for (int q = 0; q < b.count; ++q) {
    const std::uint32_t s = b.item[q];
    blocks.force[s] = Vec3(b.fx[q], b.fy[q], b.fz[q]);
    blocks.moment_first[s] = Vec3(b.tx[q], b.ty[q], b.tz[q]);
    blocks.moment_second[s] = Vec3(b.ux[q], b.uy[q], b.uz[q]);
    blocks.nonelastic[s] = Vec3(b.ex[q], b.ey[q], b.ez[q]);
    if (stick_slip) history[b.pair[q]] = Vec3(b.hx[q], b.hy[q], b.hz[q]);
  }
}

// Loads of the halo pairs whose second particle is in `block`, ascending pair index per
// particle (pair_blocks.hpp: they come before all of its other pairs).
void World::apply_halo_loads(int block) {
  const detail::PairBlocks& blocks = *pair_blocks_;
  ParticleStore& p = particles_;
  const std::uint32_t* second = neighbors_.seconds().data();
  for (std::uint32_t c = blocks.incoming_begin[block]; c < blocks.incoming_begin[block + 1]; ++c) {
    const std::uint32_t s = blocks.incoming[c], k = blocks.halo[s], j = second[k];
    if (!(pair_active_[k] & detail::pair_interacting)) continue;
    p.force[j] -= blocks.force[s];
    p.moment[j] += blocks.moment_second[s];
    dissipative_force_[j] -= blocks.nonelastic[s];
  }
}

// Loads of the halo pairs whose first particle is in `block` (the tails of its rows: they
// come after all of its other pairs).
void World::apply_outgoing_halo_loads(int block) {
  const detail::PairBlocks& blocks = *pair_blocks_;
  ParticleStore& p = particles_;
  const std::uint32_t* first = neighbors_.firsts().data();
  for (std::uint32_t s = blocks.halo_begin[block]; s < blocks.halo_begin[block + 1]; ++s) {
    const std::uint32_t k = blocks.halo[s], i = first[k];
    if (!(pair_active_[k] & detail::pair_interacting)) continue;
    p.force[i] += blocks.force[s];
    p.moment[i] += blocks.moment_first[s];
    dissipative_force_[i] += blocks.nonelastic[s];
  }
}

void World::compute_pair_forces() {
  const std::size_t np = neighbors_.size(), n = particles_.size();
  const int threads = np > detail::min_parallel_items ? omp_get_max_threads() : 1;
  prepare_batches();
  if (threads == 1) {  // one block, no halo (and no parallel region, see parallel.hpp)
    detail::ContactBatch& b = batches_[0];
    for (std::size_t k = 0; k < np;) {
      k = fill_pair_batch<false>(k, np, static_cast<std::uint32_t>(n), b);
      evaluate_pair_batch(b);
      apply_pair_batch(b);
    }
    return;
  }
  // Owner computes (pair_blocks.hpp): the halo first, shared evenly between the threads, then
  // each block by its owner. A team smaller than asked for takes the blocks in turn.
  detail::PairBlocks& blocks = *pair_blocks_;
  if (blocks.threads != threads) blocks.build(neighbors_, n, threads);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    detail::ContactBatch& b = batches_[t];
    const std::size_t h = blocks.halo.size();
    for (std::size_t s = h * t / nt, end = h * (t + 1) / nt; s < end;) {
      s = fill_pair_batch<true>(s, end, 0, b);
      evaluate_pair_batch(b);
      store_halo_batch(b);
    }
#pragma omp barrier
    for (int block = t; block < threads; block += nt) {
      apply_halo_loads(block);
      const std::size_t end = blocks.pair_begin[block + 1];
      for (std::size_t k = blocks.pair_begin[block]; k < end;) {
        k = fill_pair_batch<false>(k, end, blocks.block_begin[block + 1], b);
        evaluate_pair_batch(b);
        apply_pair_batch(b);
      }
      apply_outgoing_halo_loads(block);
    }
  }
}

// The touching candidates of wall particles q.. (from candidate c of the first) into b.
void World::fill_wall_batch(std::size_t& q, std::uint32_t& c, std::size_t end,
                            detail::ContactBatch& b) {
  const ParticleStore& p = particles_;
  int s = 0;
  for (; q < end; ++q) {
    const std::uint32_t i = wall_particles_[q];
    if (c == wall_candidate_row_[i]) wall_dissipative_power_[i] = wall_power_[i] = 0.0;
    const double ri = p.radius[i];
    for (; c < wall_candidate_row_[i + 1]; ++c) {
      if (s == detail::contact_batch_size) {
        b.count = s;
        return;
      }
      const std::uint16_t w = wall_candidates_[c];
      const double gap = (p.position[i] - wall_point_[w]).dot(walls_[w].normal);
      const bool touching = gap < ri;
      if (!touching & (wall_touching_[c] != 0)) wall_history_[c] = Vec3::Zero();  // separated
      wall_touching_[c] = touching;
      const Vec3 normal = -walls_[w].normal;  // from the particle towards the wall
      b.pair[s] = c, b.i[s] = i, b.j[s] = w;
      b.dx[s] = normal.x(), b.dy[s] = normal.y(), b.dz[s] = normal.z();
      b.gap[s] = ri - gap;
      s += touching;
    }
    if (q + 1 < end) c = wall_candidate_row_[wall_particles_[q + 1]];
  }
  b.count = s;
}

void World::apply_wall_batch(const detail::ContactBatch& b) {
  ParticleStore& p = particles_;
  for (int q = 0; q < b.count; ++q) {
    const std::uint32_t i = b.i[q];
    const Vec3& vw = wall_velocity_[b.j[q]];
    const Vec3 load(b.fx[q], b.fy[q], b.fz[q]), nonelastic(b.ex[q], b.ey[q], b.ez[q]);
    p.force[i] += load;
    p.moment[i] += Vec3(b.tx[q], b.ty[q], b.tz[q]);
    dissipative_force_[i] += nonelastic;
    wall_dissipative_power_[i] += nonelastic.dot(vw);  // powers at the walls' velocities [W]
    wall_power_[i] += load.dot(vw);
    wall_history_[b.pair[q]] = Vec3(b.hx[q], b.hy[q], b.hz[q]);
  }
}

void World::compute_wall_loads() {
  const ParticleStore& p = particles_;
  const ContactLawDef& law = def_.grain_wall;
  const std::size_t nw = walls_.size();
  // Wall placement at the time the positions refer to.
  for (std::size_t w = 0; w < nw; ++w) {
    wall_velocity_[w] = wall_velocity(walls_[w].motion, position_time_);
    wall_point_[w] = walls_[w].point + wall_offset(walls_[w].motion, position_time_);
  }
  const std::size_t nc = wall_particles_.size();
  const int threads = nc > detail::min_parallel_items ? omp_get_max_threads() : 1;
  prepare_batches();
  // Each thread takes a contiguous range of wall particles; every particle's contacts are
  // summed in candidate order whatever the range, so the result does not depend on threads.
  auto range = [&](int t, int nt) {
    detail::ContactBatch& b = wall_batches_[t];
    std::size_t q = nc * t / nt;
    const std::size_t end = nc * (t + 1) / nt;
    std::uint32_t c = q < end ? wall_candidate_row_[wall_particles_[q]] : 0;
    while (q < end) {
      fill_wall_batch(q, c, end, b);
      for (int s = 0; s < b.count; ++s) {
        const std::uint32_t i = b.i[s], w = b.j[s];
        const Vec3 dv = wall_velocity_[w] - p.velocity[i];
        const Vec3 spin = p.radius[i] * p.angular_velocity[i];
        b.vx[s] = dv.x(), b.vy[s] = dv.y(), b.vz[s] = dv.z();
        b.sx[s] = spin.x(), b.sy[s] = spin.y(), b.sz[s] = spin.z();
        const Vec3& h = wall_history_[b.pair[s]];
        b.hx[s] = h.x(), b.hy[s] = h.y(), b.hz[s] = h.z();
        if (!uniform_walls_) wall_constants(b, s, i, w);
      }
      if (!uniform_walls_)
        detail::form_coefficients(b, detail::ContactKind::plane, law.tangential, b.count);
      detail::evaluate_contacts(b, detail::ContactKind::plane, law, dt_);
      apply_wall_batch(b);
    }
  };
  if (threads == 1) {  // no region (see parallel.hpp)
    range(0, 1);
    return;
  }
#pragma omp parallel num_threads(threads)
  range(omp_get_thread_num(), omp_get_num_threads());
}

double World::kinetic_energy() const {
  const ParticleStore& p = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (ghost_.empty() || !ghost_[i])
      e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm() +
           0.5 / p.inv_inertia[i] * p.angular_velocity[i].squaredNorm();
  return e;
}

double World::potential_energy() const {
  const ParticleStore& p = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (ghost_.empty() || !ghost_[i]) e -= p.mass[i] * def_.gravity.dot(p.position[i]);
  return e;
}

double World::contact_energy() const {
  const ParticleStore& p = particles_;
  double e = 0.0;
  for (std::size_t k = 0; k < neighbors_.size(); ++k) {
    const std::uint32_t i = neighbors_.first(k), j = neighbors_.second(k);
    if (!ghost_.empty() && ghost_[i]) continue;  // the pair's owner books it
    const double overlap = p.radius[i] + p.radius[j] - (p.position[j] - p.position[i]).norm();
    if (overlap > 0.0)
      e += hertz_energy(grain_pair(p.radius[i], p.mass[i], p.material[i], p.radius[j], p.mass[j],
                                   p.material[j]),
                        overlap);
  }
  for (std::size_t w = 0; w < walls_.size(); ++w)
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!ghost_.empty() && ghost_[i]) continue;
      const double overlap = p.radius[i] - plane_distance(walls_[w], p.position[i], time_);
      if (overlap > 0.0) e += hertz_energy(grain_wall(i, w), overlap);
    }
  return e + frozen_energy_;  // the frozen pairs of sleepers (sleep_stage.cpp) are not listed
}

Vec3 World::linear_momentum() const {
  Vec3 q = Vec3::Zero();
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (ghost_.empty() || !ghost_[i]) q += particles_.mass[i] * particles_.velocity[i];
  return q;
}

std::size_t World::pair_contacts() const {
  const ParticleStore& p = particles_;
  std::size_t c = 0;
  for (std::size_t k = 0; k < neighbors_.size(); ++k) {
    const std::uint32_t i = neighbors_.first(k), j = neighbors_.second(k);
    if (!ghost_.empty() && ghost_[i]) continue;
    const double s = p.radius[i] + p.radius[j];
    if ((p.position[j] - p.position[i]).squaredNorm() < s * s) ++c;
  }
  for (const FrozenPair& e : frozen_) c += e.energy > 0.0;  // touching frozen pairs
  return c;
}

std::size_t World::wall_contacts() const {
  std::size_t c = 0;
  for (const PlaneWall& w : walls_)
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if ((ghost_.empty() || !ghost_[i]) &&
          plane_distance(w, particles_.position[i], time_) < particles_.radius[i])
        ++c;
  return c;
}

}  // namespace psy
