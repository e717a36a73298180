// granular_rods.psy: psy's definitions (scene_def.hpp) and its World (world.hpp), as README's
// "psy alone" uses them.
#include "bindings.hpp"
#include "particle_views.hpp"

#include "psy/contact_laws.hpp"
#include "psy/world.hpp"

namespace granular_rods {

namespace {

// psy.World: a World with the id-order copy of its particles that the numpy views show
// (World::snapshot_particles), rewritten in place by every step.
struct ViewedWorld {
  explicit ViewedWorld(const psy::SceneDef& scene) : world(scene) { world.snapshot_particles(particles); }
  psy::World world;
  psy::ParticleStore particles;
};

// world.particles: the particles of one World in id order, kept alive.
struct Particles {
  py::object owner;
  const psy::ParticleStore& store() const { return owner.cast<const ViewedWorld&>().particles; }
};

using Vec3s = std::vector<Eigen::Vector3d>;

void bind_definitions(py::module_& m) {
  py::class_<psy::MaterialDef>(m, "MaterialDef", "A grain or wall material.")
      .def(py::init([](std::string name, double E, double nu, double rho) {
             return psy::MaterialDef{std::move(name), E, nu, rho};
           }),
           py::arg("name") = "", py::arg("youngs_modulus") = 0.0, py::arg("poisson_ratio") = 0.0,
           py::arg("density") = 0.0)
      .def_readwrite("name", &psy::MaterialDef::name)
      .def_readwrite("youngs_modulus", &psy::MaterialDef::youngs_modulus, "E [Pa]")
      .def_readwrite("poisson_ratio", &psy::MaterialDef::poisson_ratio, "nu [-]")
      .def_readwrite("density", &psy::MaterialDef::density, "rho [kg/m^3]");
  py::class_<psy::ParticleDef>(m, "ParticleDef", "One grain: a sphere of a material.")
      .def(py::init<>())
      .def_readwrite("position", &psy::ParticleDef::position, "[m]")
      .def_readwrite("velocity", &psy::ParticleDef::velocity, "[m/s]")
      .def_readwrite("angular_velocity", &psy::ParticleDef::angular_velocity, "[rad/s]")
      .def_readwrite("radius", &psy::ParticleDef::radius, "[m]")
      .def_readwrite("material", &psy::ParticleDef::material, "index into SceneDef.materials");
  py::enum_<psy::WallDef::Type>(m, "WallType").value("plane", psy::WallDef::Type::plane).value("box", psy::WallDef::Type::box);
  py::class_<psy::WallDef>(m, "WallDef", "A rigid wall; the default is the plane z = 0, normal +z.")
      .def(py::init<>())
      .def_readwrite("type", &psy::WallDef::type)
      .def_readwrite("point", &psy::WallDef::point, "plane: a point on it [m]")
      .def_readwrite("normal", &psy::WallDef::normal, "plane: unit normal into the grains' side")
      .def_readwrite("min", &psy::WallDef::min, "box: inner corner [m]")
      .def_readwrite("max", &psy::WallDef::max, "box: inner corner [m]")
      .def_readwrite("material", &psy::WallDef::material, "index into SceneDef.materials; -1: rigid");
  py::class_<psy::ContactLawDef>(m, "ContactLawDef", "The contact law of grain pairs or of grains and walls.")
      .def(py::init<>())
      .def_readwrite("damping_ratio", &psy::ContactLawDef::damping_ratio, "xi of Eq. (10)")
      .def_readwrite("friction", &psy::ContactLawDef::friction, "mu_d of Eq. (13)");
  py::bind_vector<std::vector<psy::MaterialDef>>(m, "MaterialDefList");
  py::bind_vector<std::vector<psy::ParticleDef>>(m, "ParticleDefList");
  py::bind_vector<std::vector<psy::WallDef>>(m, "WallDefList");
  py::class_<psy::SceneDef>(m, "SceneDef",
                            "A granular scene as plain data; World resolves and steps it. Lists "
                            "are edited in place (scene.materials.append(...)).")
      .def(py::init<>())
      .def_readwrite("materials", &psy::SceneDef::materials)
      .def_readwrite("particles", &psy::SceneDef::particles)
      .def_readwrite("walls", &psy::SceneDef::walls)
      .def_readwrite("gravity", &psy::SceneDef::gravity, "g [m/s^2]")
      .def_readwrite("drag", &psy::SceneDef::drag, "c_F of Eq. (4) [N s/m]")
      .def_readwrite("fluid_velocity", &psy::SceneDef::fluid_velocity, "v_F of Eq. (4) [m/s]")
      .def_readwrite("grain_grain", &psy::SceneDef::grain_grain)
      .def_readwrite("grain_wall", &psy::SceneDef::grain_wall)
      .def_readwrite("dt", &psy::SceneDef::dt, "time step [s]; 0: t_c / 20 of Eq. (37)")
      .def_readwrite("impact_velocity", &psy::SceneDef::impact_velocity, "v_rel of Eq. (37) [m/s]; 0: estimated")
      .def_readwrite("track_orientation", &psy::SceneDef::track_orientation);
}

void bind_world(py::module_& m) {
  py::class_<Particles> particles(m, "Particles",
                                  "The particles of a World in id order: read-only numpy views "
                                  "(owndata False) on the world's id-order copy, rewritten in "
                                  "place by step().");
  bind_particle_arrays(particles);
  using W = ViewedWorld;
  py::class_<W>(m, "World",
                "The DEM system of Sect. 2 advanced by velocity-Verlet: resolves the "
                "scene (generated grains, dt of Eq. 37), then steps it.")
      .def(py::init<const psy::SceneDef&>(), py::arg("scene"))
      .def(
          "step",
          [](W& w) {
            {
              py::gil_scoped_release nogil;
              w.world.step();
            }
            w.world.snapshot_particles(w.particles);  // the views, as of this step
          },
          "One step of dt (the GIL released).")
      .def_property_readonly("time", [](const W& w) { return w.world.time(); }, "[s]")
      .def_property_readonly("dt", [](const W& w) { return w.world.dt(); }, "[s]")
      .def_property_readonly("steps", [](const W& w) { return w.world.steps(); })
      .def("dt_reason", [](const W& w) { return w.world.dt_reason(); }, "How dt was chosen.")
      .def_property_readonly("particles", [](py::object self) { return Particles{self}; })
      .def(
          "set_external_loads",
          [](W& w, const Vec3s& forces, const Vec3s& moments) { w.world.set_external_loads(forces, moments); },
          py::arg("forces"), py::arg("moments"),
          "f_str, m_str of Eq. (2-3), one per particle in id order, held until replaced.")
      .def(
          "set_applied_forces",
          [](W& w, const Vec3s& forces) {
            w.world.set_applied_forces(forces);
            w.world.snapshot_particles(w.particles);  // the held forces take them at once
          },
          py::arg("forces"),
          "Forces of your own, one per particle in id order [N], acting from now on and held "
          "until replaced ([] removes them); their work is applied_work.")
      .def_property_readonly("applied_work", [](const W& w) { return w.world.applied_work(); }, "[J]")
      .def("kinetic_energy", [](const W& w) { return w.world.kinetic_energy(); }, "translational + rotational [J]")
      .def("potential_energy", [](const W& w) { return w.world.potential_energy(); },
           "gravity, relative to the origin [J]")
      .def("contact_energy", [](const W& w) { return w.world.contact_energy(); },
           "elastic Hertz energy of all contacts [J]")
      .def("dissipated_energy", [](const W& w) { return w.world.dissipated_energy(); }, "[J] since t = 0")
      .def("wall_work", [](const W& w) { return w.world.wall_work(); }, "work of moving walls [J] since t = 0");
  m.def("damping_ratio_for_restitution", &psy::damping_ratio_for_restitution, py::arg("e"),
        "xi of Eq. (10) that gives the coefficient of restitution e.");
}

}  // namespace

void register_psy(py::module_& m) {
  bind_definitions(m);
  bind_world(m);
}

}  // namespace granular_rods
