#pragma once
// Small builders shared by the psy tests.
#include <cmath>
#include <numbers>

#include <string>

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

}  // namespace psy_test
