#pragma once
// Plain definitions of a granular scene. Built once (from a case file or by code),
// validated at the edge, immutable afterwards. Defaults are documented in place.
#include <optional>
#include <string>
#include <vector>

#include "psy/sleep.hpp"
#include "psy/vec.hpp"

namespace psy {

struct MaterialDef {
  std::string name;
  double youngs_modulus = 0.0;  // E [Pa]
  double poisson_ratio = 0.0;   // nu [-]
  double density = 0.0;         // rho [kg/m^3]
};

// Eq. (5): f = (kappa1 d^-lambda1 - kappa2 d^-lambda2) n_ij, active while d < cutoff.
struct NearFieldDef {
  double kappa1 = 0.0, lambda1 = 0.0;  // attractive part
  double kappa2 = 0.0, lambda2 = 0.0;  // repulsive part
  double cutoff = 0.0;                 // centre distance [m]; 0 -> no near-field force
};

enum class TangentialLaw { sliding, stick_slip };          // Eq. 13-16 | spring-dashpot + Coulomb cap
enum class SlidingVelocity { contact_point, centers };     // with omega x r | Eq. 15 literally
enum class SpatialOrder { automatic, off, on };  // of the grains in memory (World)

// Damping ratio and friction for one pair of materials, overriding the law's defaults.
// Grain-grain: materials a and b of the two grains (either order). Grain-wall: a is the grain's
// material, b the wall's (-1: a rigid wall without material).
struct MaterialPairDef {
  int material_a = 0;
  int material_b = 0;
  double damping_ratio = 0.0;  // xi of Eq. (10)
  double friction = 0.0;       // mu_d of Eq. (13)
};

struct ContactLawDef {
  double damping_ratio = 0.0;  // xi of Eq. (10)
  double friction = 0.0;       // mu_d of Eq. (13)
  TangentialLaw tangential = TangentialLaw::sliding;
  SlidingVelocity sliding_velocity = SlidingVelocity::contact_point;
  NearFieldDef near_field;     // grain-grain only
  std::vector<MaterialPairDef> pairs;  // per-material-pair xi and mu_d; empty -> the two above
};

// Prescribed rigid motion of a wall: offset(t) added to its reference placement.
struct MotionDef {
  enum class Type { none, sine, linear };
  Type type = Type::none;
  Vec3 amplitude = Vec3::Zero();  // sine: offset = amplitude sin(2 pi f t)
  double frequency = 0.0;         // [Hz]
  Vec3 velocity = Vec3::Zero();   // linear: offset = velocity t
};

struct WallDef {
  enum class Type { plane, box };
  Type type = Type::plane;
  Vec3 point = Vec3::Zero();       // plane: a point on it
  Vec3 normal = Vec3::UnitZ();     // plane: unit normal pointing into the granular side
  Vec3 min = Vec3::Zero();         // box: inner corners; grains live inside
  Vec3 max = Vec3::Zero();
  std::vector<std::string> open;   // box faces left out: "+x","-x","+y","-y","+z","-z"
  int material = -1;               // index into SceneDef::materials; -1 -> rigid, the grain's own
  MotionDef motion;
};

struct ParticleDef {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  double radius = 0.0;
  int material = 0;  // index into SceneDef::materials
};

// Random sequential addition of non-overlapping spheres in a box region.
struct GenerateDef {
  Vec3 region_min = Vec3::Zero(), region_max = Vec3::Zero();
  double packing_fraction = 0.0;  // stop at this solid fraction, or
  int count = 0;                  // at this many particles (whichever is given)
  double radius_mean = 0.0;       // constant radius when radius_std == 0
  double radius_std = 0.0;        // normal distribution of the radius
  double truncate_sigmas = 3.0;
  unsigned seed = 1;
  int material = 0;
  Vec3 velocity = Vec3::Zero();
};

struct SceneDef {
  std::vector<MaterialDef> materials;
  std::vector<ParticleDef> particles;
  std::size_t listed_particles = 0;   // the first ones, from /particles/list; the rest generated
  std::optional<GenerateDef> generate;
  Vec3 gravity = Vec3::Zero();        // g [m/s^2]; zero -> none
  double drag = 0.0;                  // c_F of Eq. (4) [N s/m]
  Vec3 fluid_velocity = Vec3::Zero(); // v_F of Eq. (4)
  ContactLawDef grain_grain;
  ContactLawDef grain_wall;
  std::vector<WallDef> walls;
  double dt = 0.0;                    // time step [s]; 0 -> derive from Eq. (37)
  double impact_velocity = 0.0;       // v_rel of Eq. (37) for dt "auto" [m/s]; 0 -> estimated
  double neighbor_skin = 0.0;         // Verlet skin [m]; 0 -> automatic (World::skin_reason)
  // Integrate ParticleStore::orientation (~7 % of a settling run when on; no law, output or
  // coupling reads it: spheres' loads do not depend on their orientation).
  bool track_orientation = false;
  // Grains kept in memory along a space-filling curve (World::stable_ids; see reorder.cpp).
  // automatic: sorts when the grains' pair-stage data exceed the L2 cache, their stored order
  // has lost its locality and no external loads are set; on: sorts every 20 rebuilds.
  SpatialOrder spatial_order = SpatialOrder::automatic;
  // Sleeping grains (psy/sleep.hpp): automatic thresholds unless given; off, or on.
  SleepDef sleep;
};

}  // namespace psy
