# psy alone, from Python: a glass bead dropped onto a rigid floor rebounds with its restitution.
import math

import granular_rods as gr

scene = gr.psy.SceneDef()
scene.materials.append(gr.psy.MaterialDef("glass", 63e9, 0.23, 2500))  # E [Pa], nu, rho [kg/m^3]
bead = gr.psy.ParticleDef()
bead.position = [0.0, 0.0, 0.05]  # [m]
bead.radius = 0.002
scene.particles.append(bead)
scene.walls.append(gr.psy.WallDef())  # the plane z = 0, normal +z, rigid
scene.gravity = [0.0, 0.0, -9.81]
scene.grain_wall.damping_ratio = gr.psy.damping_ratio_for_restitution(0.5)  # xi of Eq. (10)
world = gr.psy.World(scene)  # dt = 0: t_c / 20 of Eq. (37)
print(world.dt_reason())
top, bounced = 0.0, False  # highest point after the first bounce
z, vz = world.particles.position[0, 2:], world.particles.velocity[0, 2:]  # views, no copies
while world.time < 0.3:
    world.step()
    bounced = bounced or vz[0] > 0.0
    if bounced:
        top = max(top, z[0])
print(f"dropped from 0.05 m, rebounds to {top:.4f} m: "
      f"restitution {math.sqrt((top - bead.radius) / (0.05 - bead.radius)):.3f}")
