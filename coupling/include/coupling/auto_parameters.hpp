#pragma once
// "auto" values of Sect. 6 for the grain-rod contact:
//   epsilon_n: the Hertz force of Eq. (7)_2 of a typical pair at a penetration of 5 % of its
//              effective radius, as the equivalent linear (secant) spring F(delta) / delta;
//   c_n:       Eq. (10) for the same pair and penetration with a given damping ratio xi;
//   dt:        Eq. (37), t_c / 20 of the pair with the shortest Hertz contact time.
// A "pair" is a grain and a rod-node sphere: the rod's cross-section radius and material, and
// the mass of one rod element (the rod body the grain hits). A rod given by explicit section
// constants has no E, nu: it is taken as rigid (E -> inf, Eq. 12) and the lines say so.
#include <string>
#include <vector>

#include "coupling/coupling_def.hpp"
#include "psy/pair_properties.hpp"
#include "psy/time_step.hpp"

namespace coupling {

inline constexpr double kTypicalPenetration = 0.05;  // delta / r* of Sect. 6

// Secant stiffness of Eq. (7)_2 at delta = fraction r*: 4/3 sqrt(r*) E* delta^(1/2) [N/m].
double hertz_secant_penalty(const psy::PairProperties& pair, double fraction = kTypicalPenetration);

// Eq. (10) at delta = fraction r*: 2 xi sqrt(2 sqrt(r*) E* m*) delta^(1/4) [N s/m].
double hertz_typical_damping(const psy::PairProperties& pair, double xi,
                             double fraction = kTypicalPenetration);

// The rod side of a grain-rod pair for rod `rod` of `rods`.
struct RodSphere {
  double radius = 0.0;        // cross-section (contact) radius [m]
  double element_mass = 0.0;  // rhoA times the mean element length [kg]
  double modulus = 0.0;       // E [Pa]; 0 -> rigid
  double poisson = 0.0;       // nu [-]
};
RodSphere rod_sphere(const giraffe::ModelDef& rods, int rod);

// Pair properties of a grain (radius r, mass m, material) with a rod sphere (Eq. 8, 11, 12).
psy::PairProperties grain_rod_pair(double grain_radius, double grain_mass,
                                   const psy::MaterialDef& grain_material, const RodSphere& rod);

// What was derived, with one human-readable line per value.
struct GrainRodAuto {
  double penalty = 0.0;      // [N/m]
  double damping = 0.0;      // [N s/m]
  double time_step = 0.0;    // Eq. (37) over grain-rod pairs [s]; 0 -> no grain-rod pair
  double v_rel = 0.0;        // the impact speed of Eq. (37) [m/s] and where it came from
  std::string v_reason;
  std::vector<std::string> lines;
};

// Resolves the "auto" entries of `law` (penalty_auto, damping_auto) for the grains of the
// resolved `scene` (generated ones included) and the rods of `rods`, and evaluates Eq. (37) for
// the grain-rod pairs: the smallest grain of each material against every rod, at the case's
// v_rel (resolved_case.hpp). The typical pair for epsilon_n and c_n is a grain of the mean radius
// (material of the first grain) against each rod; the stiffest rod is used.
// Throws std::runtime_error when there is no grain or no rod.
GrainRodAuto derive_grain_rod(const GrainRodContactDef& law, const psy::SceneDef& scene,
                              const giraffe::ModelDef& rods, const psy::ImpactSpeed& v_rel);

}  // namespace coupling
