// psy alone: a glass bead dropped onto a rigid floor rebounds with the restitution it was given.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "psy/contact_laws.hpp"
#include "psy/world.hpp"

int main() {
  psy::SceneDef scene;
  scene.materials.push_back({"glass", 63e9, 0.23, 2500});  // E [Pa], nu, rho [kg/m^3]
  psy::ParticleDef bead;
  bead.position = {0.0, 0.0, 0.05};  // [m]
  bead.radius = 0.002;
  scene.particles.push_back(bead);
  scene.walls.push_back(psy::WallDef{});  // the plane z = 0, normal +z, rigid
  scene.gravity = {0.0, 0.0, -9.81};
  scene.grain_wall.damping_ratio = psy::damping_ratio_for_restitution(0.5);  // xi of Eq. (10)
  psy::World world(scene);               // dt = 0: t_c / 20 of Eq. (37)
  std::printf("%s\n", world.dt_reason().c_str());
  double top = 0.0;  // highest point after the first bounce
  bool bounced = false;
  while (world.time() < 0.3) {
    world.step();
    const psy::ParticleStore now = world.particle_snapshot();
    bounced = bounced || now.velocity[0].z() > 0.0;
    if (bounced) top = std::max(top, now.position[0].z());
  }
  std::printf("dropped from 0.05 m, rebounds to %.4f m: restitution %.3f\n", top,
              std::sqrt((top - bead.radius) / (0.05 - bead.radius)));
}
