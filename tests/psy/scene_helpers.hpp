#pragma once
// Small builders shared by the psy tests.
#include <cmath>
#include <cstring>
#include <numbers>

#include <string>
#include <vector>

#include "io/scene_reader.hpp"
#include "psy/scene_def.hpp"

namespace psy_test {

// A shipped case's granular scene, read from its file as the psy executable reads it
// (`path` relative to the source tree).
inline psy::SceneDef shipped_scene(const std::string& path) {
  const std::string file = std::string(SOURCE_DIR) + "/" + path;
  io::Document doc = io::Document::from_file(file);
  const io::RunDef run = io::read_run(doc.root(), file);
  return io::read_scene(doc.root(), io::read_materials(doc.root()), run);
}

inline psy::MaterialDef material(double E, double nu, double rho) {
  return {"m", E, nu, rho};
}

// Random sequential addition in [lo, hi] of radii mean +- std (seeded); count or packing set after.
inline psy::GenerateDef generator(const psy::Vec3& lo, const psy::Vec3& hi, double mean, double std, unsigned seed) {
  psy::GenerateDef g;
  g.region_min = lo;
  g.region_max = hi;
  g.radius_mean = mean;
  g.radius_std = std;
  g.seed = seed;
  return g;
}

inline double sphere_mass(double r, double rho) {
  return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// A floor z = 0 (rigid plane, normal +z).
inline psy::WallDef floor_wall() {
  psy::WallDef w;
  w.type = psy::WallDef::Type::plane;
  w.point = psy::Vec3::Zero();
  w.normal = psy::Vec3::UnitZ();
  return w;
}

inline psy::ParticleDef particle(const psy::Vec3& x, const psy::Vec3& v, double r) {
  psy::ParticleDef p;
  p.position = x;
  p.velocity = v;
  p.radius = r;
  return p;
}

// A column of 4 x 4 x layers grains of two sizes poured onto a shaken floor, stick-slip
// friction everywhere.
inline psy::SceneDef shaken_column(int layers) {
  psy::SceneDef s;
  s.materials.push_back(material(1e7, 0.3, 2500));
  s.gravity = psy::Vec3(0, 0, -9.81);
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const double r = (i + j + k) % 2 ? 0.010 : 0.008;
        s.particles.push_back(particle(psy::Vec3(0.021 * i + 0.001 * k, 0.021 * j, 0.011 + 0.021 * k),
                                       psy::Vec3(0.1 * (j - 1.5), 0.05 * i, 0), r));
      }
  psy::WallDef floor = floor_wall();
  floor.motion.type = psy::MotionDef::Type::sine;
  floor.motion.amplitude = psy::Vec3(0.001, 0, 0.0005);
  floor.motion.frequency = 20;
  s.walls.push_back(floor);
  s.grain_grain.tangential = psy::TangentialLaw::stick_slip;
  s.grain_grain.friction = 0.4;
  s.grain_grain.damping_ratio = 0.3;
  s.grain_wall = s.grain_grain;
  s.dt = 2e-5;
  return s;
}

// The same bytes: a trajectory compared to the bit.
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace psy_test
