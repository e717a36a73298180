// Driver for scripts/bench_dem_settling.sh: the scene of the settling benchmark deck
// (same as its to_case.py) built directly as a psy::SceneDef from a gen_lattice.py "id x y z"
// file, run for NSTEPS steps. Prints one line: N, steps, wall seconds of the stepping loop,
// particle-steps/s, listed pairs and contacts at the end, the centre of mass height, the kinetic
// energy, and the time per stage.
// Usage: bench_dem_driver LATTICE.txt LX LY NSTEPS   (env SPATIAL_ORDER: on, off, automatic;
//        NEIGHBOR_SKIN: auto or a skin in m, default the deck's 0.002)
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "psy/contact_laws.hpp"
#include "psy/world.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s LATTICE.txt LX LY NSTEPS\n", argv[0]);
    return 2;
  }
  const double lx = std::atof(argv[2]), ly = std::atof(argv[3]);
  const long nsteps = std::atol(argv[4]);
  psy::SceneDef def;
  def.materials = {{"grain", 1e7, 0.3, 2500.0}};
  std::ifstream in(argv[1]);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    long id;
    psy::ParticleDef p;
    s >> id >> p.position[0] >> p.position[1] >> p.position[2];
    p.radius = 0.005;
    def.particles.push_back(p);
  }
  def.gravity = psy::Vec3(0, 0, -9.81);
  def.dt = 5e-5;
  def.neighbor_skin = 0.002;  // the deck's (and LIGGGHTS') skin; NEIGHBOR_SKIN=auto: psy's own
  if (const char* skin = std::getenv("NEIGHBOR_SKIN"))
    def.neighbor_skin = std::string(skin) == "auto" ? 0.0 : std::atof(skin);
  for (psy::ContactLawDef* law : {&def.grain_grain, &def.grain_wall}) {
    law->damping_ratio = psy::damping_ratio_for_restitution(0.5);
    law->friction = 0.3;
    law->tangential = psy::TangentialLaw::stick_slip;
  }
  auto plane = [](psy::Vec3 x, psy::Vec3 n) {
    psy::WallDef w;
    w.point = x;
    w.normal = n;
    return w;
  };
  def.walls = {plane({0, 0, 0}, {0, 0, 1}), plane({0, 0, 0}, {1, 0, 0}),
               plane({lx, 0, 0}, {-1, 0, 0}), plane({0, 0, 0}, {0, 1, 0}),
               plane({0, ly, 0}, {0, -1, 0})};
  if (const char* order = std::getenv("SPATIAL_ORDER"))  // on | off | automatic (default)
    def.spatial_order = std::string(order) == "on"    ? psy::SpatialOrder::on
                        : std::string(order) == "off" ? psy::SpatialOrder::off
                                                      : psy::SpatialOrder::automatic;
  psy::World world(def);
  std::printf("psy %s\npsy %s\n", world.spatial_order_reason().c_str(), world.skin_reason().c_str());
  const double t0 = omp_get_wtime();
  for (long s = 0; s < nsteps; ++s) world.step();
  const double wall = omp_get_wtime() - t0;
  // As stored (no id-order copy of the grains: it would count in the peak memory).
  const psy::ParticleStore& p = world.particles_as_stored();
  const double n = static_cast<double>(p.size());
  double zc = 0.0;
  for (const psy::Vec3& x : p.position) zc += x.z() / n;
  std::printf("psy N=%zu steps=%ld threads=%d wall=%.3f s rate=%.4g particle-steps/s "
              "listed_pairs=%zu pair_contacts=%zu wall_contacts=%zu zcm=%.5f kinetic=%.3g J rebuilds=%ld sorted=%s\n",
              p.size(), nsteps, omp_get_max_threads(), wall,
              n * static_cast<double>(nsteps) / wall, world.neighbors().size(), world.pair_contacts(),
              world.wall_contacts(), zc, world.kinetic_energy(), world.neighbors().builds(),
              world.stable_ids().empty() ? "no" : "yes");
  std::printf("psy stages:");
  for (psy::Stage s : psy::step_stages)
    std::printf(" %s=%.3f", psy::stage_name(s), world.stage_seconds(s));
  std::printf("\npsy %s\n", world.neighbor_summary().c_str());
  return 0;
}
