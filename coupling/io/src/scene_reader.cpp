#include "io/scene_reader.hpp"

#include <filesystem>
#include <iostream>
#include <numbers>

#include "psy/generate.hpp"
#include "io/run_limits.hpp"
#include "io/scene_checks.hpp"
#include "psy/walls.hpp"

namespace io {

namespace {

// A positive number (the threshold), true (the default), or false / "off".
double read_energy_guard(const JsonNode& node) {
  if (node.raw().is_boolean()) return node.boolean() ? kDefaultEnergyGuard : 0.0;
  if (node.is_string()) {
    node.one_of({"off"});
    return 0.0;
  }
  if (!node.is_number()) node.fail_expected("a positive number, true, false or \"off\"");
  return node.positive();
}

}  // namespace

RunDef read_run(const JsonNode& root, const std::string& case_path) {
  RunDef run;
  run.case_file = case_path;
  run.description = root.string_or("description", "");
  if (auto time = root.find("time")) {
    run.has_time = true;
    run.end = time->at("end").positive();
    if (auto dt = time->find("dt")) {
      if (dt->is_string()) {
        dt->one_of({"auto"});
        run.dt_auto = true;
      } else {
        if (!dt->is_number()) dt->fail_expected("a positive number or \"auto\"");
        run.dt = dt->positive();
        if (run.dt < kSmallestStep)
          dt->fail_expected("a step of at least 1e-280 s (cases/README.md, \"Limits\")");
      }
    } else {
      run.dt_auto = true;
    }
    run.output_interval = time->positive_or("output_interval", run.end / 100.0);
    run.impact_velocity = time->positive_or("impact_velocity", 0.0);
    // A run of fewer than 10 steps resolves nothing in time (cases/README.md, "Limits").
    if (!run.dt_auto && run.dt > run.end / 10.0)
      time->at("dt").fail_expected("a step of at most /time/end / 10 (a run of at least 10 steps)");
  }

  if (auto solver = root.find("solver"))
    if (auto guard = solver->find("energy_guard")) run.energy_guard = read_energy_guard(*guard);

  std::filesystem::path out = std::filesystem::path(case_path).stem().string() + ".h5";
  if (std::filesystem::path(case_path).stem() == "case")
    out = std::filesystem::path(case_path).parent_path().filename().string() + ".h5";
  run.output_file = out.string();
  if (auto output = root.find("output")) {
    if (auto file = output->find("file")) {
      run.output_file = file->string();
      if (run.output_file.empty()) file->fail_expected("a file name");
    }
  }
  // "auto" unless told otherwise (the interval is set once dt is known: run_program).
  run.checkpoint_auto = true;
  if (auto output = root.find("output"))
    if (auto every = output->find("checkpoint_interval")) {
      if (every->is_string()) {
        every->one_of({"auto"});
      } else if (every->raw().is_boolean()) {
        if (every->boolean()) every->fail_expected("a time [s], \"auto\" or false");
        run.checkpoint_auto = false;
      } else {
        if (!every->is_number()) every->fail_expected("a time [s], \"auto\" or false");
        run.checkpoint_interval = every->positive();
        run.checkpoint_auto = false;
      }
    }
  return run;
}

std::vector<psy::MaterialDef> read_materials(const JsonNode& root) {
  std::vector<psy::MaterialDef> out;
  auto materials = root.find("materials");
  if (!materials) return out;
  if (!materials->is_object()) materials->fail_expected("an object of named materials");
  for (const std::string& name : materials->keys()) {
    const JsonNode m = materials->at(name);
    psy::MaterialDef def;
    def.name = name;
    def.youngs_modulus = m.at("E").positive();
    def.poisson_ratio = m.at("nu").number();
    if (!(def.poisson_ratio > -1.0 && def.poisson_ratio < 0.5))
      m.at("nu").fail_expected("a Poisson ratio in (-1, 0.5) (the bounds of an isotropic elastic solid)");
    def.density = m.at("density").positive();
    out.push_back(def);
  }
  return out;
}

int material_index(const std::vector<psy::MaterialDef>& materials, const JsonNode& name) {
  const std::string s = name.string();
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == s) return static_cast<int>(i);
  std::string known;
  for (const auto& m : materials) known += (known.empty() ? "\"" : ", \"") + m.name + "\"";
  name.fail_expected("a material defined under /materials (" +
                     (known.empty() ? std::string("none is defined") : known) + ")");
}

namespace {

psy::MotionDef read_motion(const JsonNode& node) {
  psy::MotionDef m;
  if (node.at("type").one_of({"sine", "linear"}) == "linear") {
    m.type = psy::MotionDef::Type::linear;
    m.velocity = node.at("velocity").vec3();
    return m;
  }
  m.type = psy::MotionDef::Type::sine;  // x = amplitude sin(2 pi f t)
  m.amplitude = node.at("amplitude").position();
  m.frequency = node.at("frequency").positive();
  return m;
}

psy::NearFieldDef read_near_field(const JsonNode& node) {
  psy::NearFieldDef nf;
  nf.kappa1 = node.non_negative_or("kappa1", 0.0);
  nf.lambda1 = node.non_negative_or("lambda1", 0.0);
  nf.kappa2 = node.non_negative_or("kappa2", 0.0);
  nf.lambda2 = node.non_negative_or("lambda2", 0.0);
  nf.cutoff = node.non_negative_or("cutoff", 0.0);
  if ((nf.kappa1 > 0.0 || nf.kappa2 > 0.0) && nf.cutoff == 0.0)
    node.fail("a near-field force needs \"cutoff\" > 0 (centre distance beyond which it vanishes)");
  return nf;
}

// "pairs": [{"materials": [a, b], "damping_ratio", "friction"}]; for grain-wall laws b may be
// null (a rigid wall without material).
psy::MaterialPairDef read_material_pair(const JsonNode& node, const psy::ContactLawDef& law,
                                   const std::vector<psy::MaterialDef>& materials, bool wall) {
  psy::MaterialPairDef pair;
  const auto names = node.at("materials").items(2);
  if (names.size() != 2) node.at("materials").fail_expected("an array of 2 material names");
  pair.material_a = material_index(materials, names[0]);
  pair.material_b = wall && names[1].raw().is_null() ? -1 : material_index(materials, names[1]);
  pair.damping_ratio = node.non_negative_or("damping_ratio", law.damping_ratio);
  pair.friction = node.non_negative_or("friction", law.friction);
  return pair;
}

psy::ContactLawDef read_grain_law(const JsonNode& node, bool wall, const std::vector<psy::MaterialDef>& materials) {
  psy::ContactLawDef law;
  law.damping_ratio = node.non_negative_or("damping_ratio", 0.0);
  law.friction = node.non_negative_or("friction", 0.0);
  if (auto t = node.find("tangential"))
    law.tangential = t->one_of({"sliding", "stick_slip"}) == "sliding" ? psy::TangentialLaw::sliding
                                                                       : psy::TangentialLaw::stick_slip;
  if (auto s = node.find("sliding_velocity"))
    law.sliding_velocity = s->one_of({"contact_point", "centers"}) == "centers"
                               ? psy::SlidingVelocity::centers
                               : psy::SlidingVelocity::contact_point;
  if (!wall) {
    if (auto nf = node.find("near_field")) law.near_field = read_near_field(*nf);
  }
  if (auto pairs = node.find("pairs"))
    for (const JsonNode& p : pairs->items()) law.pairs.push_back(read_material_pair(p, law, materials, wall));
  return law;
}

psy::WallDef read_wall(const JsonNode& node, const std::vector<psy::MaterialDef>& materials) {
  psy::WallDef w;
  const std::string type = node.at("type").one_of({"plane", "box"});
  if (type == "plane") {
    w.type = psy::WallDef::Type::plane;
    w.point = node.at("point").position();
    w.normal = node.at("normal").unit_vec3();
  } else {
    w.type = psy::WallDef::Type::box;
    w.min = node.at("min").position();
    w.max = node.at("max").position();
    for (int k = 0; k < 3; ++k)
      if (!(w.max[k] > w.min[k])) node.at("max").fail_expected("each coordinate above \"min\"");
    if (auto open = node.find("open"))
      for (const JsonNode& face : open->items()) w.open.push_back(face.one_of({"+x", "-x", "+y", "-y", "+z", "-z"}));
  }
  if (auto m = node.find("material")) w.material = material_index(materials, *m);
  if (auto motion = node.find("motion")) w.motion = read_motion(*motion);
  return w;
}

psy::ParticleDef read_particle(const JsonNode& node, int default_material,
                          const std::vector<psy::MaterialDef>& materials) {
  psy::ParticleDef p;
  p.position = node.at("position").position();
  p.velocity = node.vec3_or("velocity", psy::Vec3::Zero());
  p.angular_velocity = node.vec3_or("angular_velocity", psy::Vec3::Zero());
  p.radius = node.at("radius").positive();
  p.material = default_material;
  if (auto m = node.find("material")) p.material = material_index(materials, *m);
  if (p.material < 0) node.fail("missing \"material\" (give it here or in /particles/material)");
  return p;
}

psy::GenerateDef read_generate(const JsonNode& node, int default_material,
                          const std::vector<psy::MaterialDef>& materials) {
  psy::GenerateDef g;
  const JsonNode region = node.at("region");
  g.region_min = region.at("min").position();
  g.region_max = region.at("max").position();
  for (int k = 0; k < 3; ++k)
    if (!(g.region_max[k] > g.region_min[k])) region.at("max").fail_expected("each coordinate above \"min\"");
  const bool by_fraction = node.has("packing_fraction"), by_count = node.has("count");
  if (by_fraction == by_count) node.fail("give exactly one of \"packing_fraction\" and \"count\"");
  if (by_fraction) {
    g.packing_fraction = node.at("packing_fraction").in_range(0.0, 0.6);
    if (g.packing_fraction <= 0.0) node.at("packing_fraction").fail_expected("a fraction in (0, 0.6]");
  } else {
    g.count = node.at("count").positive_integer();
  }
  const JsonNode radius = node.at("radius");
  if (radius.is_number()) {
    g.radius_mean = radius.positive();
  } else {
    radius.at("distribution").one_of({"normal", "constant"});
    g.radius_mean = radius.at("mean").positive();
    g.radius_std = radius.non_negative_or("std", 0.0);
    // below 0.1 sigma, fewer than 8 % of the normal draws fall inside: drawing would not end
    if (auto t = radius.find("truncate_sigmas")) g.truncate_sigmas = t->in_range(0.1, 100.0);
    if (g.radius_mean - g.truncate_sigmas * g.radius_std <= 0.0)
      radius.fail("mean - truncate_sigmas * std must stay positive (no radius may be <= 0)");
  }
  if (auto seed = node.find("seed")) g.seed = static_cast<unsigned>(seed->non_negative_integer());
  g.velocity = node.vec3_or("velocity", psy::Vec3::Zero());
  g.material = default_material;
  if (auto m = node.find("material")) g.material = material_index(materials, *m);
  if (g.material < 0) node.fail("missing \"material\" (give it here or in /particles/material)");
  return g;
}

// A generator whose region reaches behind a plane wall by more than the mean radius would place
// grains wholly behind it (refused after generating by the initial-overlap check; here before).
void refuse_region_behind_walls(const psy::GenerateDef& g, const std::vector<psy::WallDef>& walls, const JsonNode& region) {
  for (const psy::PlaneWall& w : expand_walls(walls))
    for (int corner = 0; corner < 8; ++corner) {
      psy::Vec3 x;
      for (int k = 0; k < 3; ++k) x[k] = (corner >> k) & 1 ? g.region_max[k] : g.region_min[k];
      const double behind = -plane_distance(w, x, 0.0);
      if (behind > g.radius_mean)
        region.fail("reaches " + std::to_string(behind) + " m behind the wall /walls/" + std::to_string(w.source) +
                    ": grains placed there would start behind it (expected a region on the grains' side of every wall)");
    }
}

// Grains a generator will place: `count`, or the packing fraction of the region over the mean
// sphere volume, E[r^3] = mean^3 + 3 mean std^2 (truncation ignored).
std::size_t generated_count_estimate(const psy::GenerateDef& g) {
  if (g.count > 0) return static_cast<std::size_t>(g.count);
  const double r = g.radius_mean, s = g.radius_std;
  const double sphere = 4.0 / 3.0 * std::numbers::pi * (r * r * r + 3.0 * r * s * s);
  const double n = g.packing_fraction * (g.region_max - g.region_min).prod() / sphere;
  return n < 1e18 ? static_cast<std::size_t>(n) + 1 : static_cast<std::size_t>(1e18);
}

// /solver/sleep: false (also the default), "auto", true, or an object of thresholds.
psy::SleepDef read_sleep(const JsonNode& node) {
  psy::SleepDef d;
  if (node.is_string()) {
    node.one_of({"auto"});
    d.mode = psy::SleepDef::Mode::automatic;
  } else if (node.raw().is_boolean()) {
    d.mode = node.boolean() ? psy::SleepDef::Mode::on : psy::SleepDef::Mode::off;
  } else if (node.raw().is_object()) {
    d.mode = psy::SleepDef::Mode::on;
    d.speed = node.positive_or("speed", 0.0);
    d.acceleration = node.positive_or("acceleration", 0.0);
    d.time = node.positive_or("time", 0.0);
  } else {
    node.fail_expected("\"auto\", true, false or an object of thresholds (speed, acceleration, time)");
  }
  return d;
}

}  // namespace

psy::SceneDef read_scene(const JsonNode& root, const std::vector<psy::MaterialDef>& materials,
                    const RunDef& run) {
  psy::SceneDef s;
  std::size_t listed = 0;  // particles from /particles/list, before the generated ones
  s.materials = materials;
  s.dt = run.dt_auto ? 0.0 : run.dt;
  s.gravity = root.acceleration_or("gravity", psy::Vec3::Zero());
  s.impact_velocity = run.impact_velocity;
  if (auto neighbor = root.find("neighbor")) s.neighbor_skin = neighbor->at("skin").positive();
  if (auto solver = root.find("solver"))
    if (auto sleep = solver->find("sleep")) s.sleep = read_sleep(*sleep);
  if (auto fluid = root.find("fluid")) {
    s.drag = fluid->non_negative_or("drag", 0.0);
    s.fluid_velocity = fluid->vec3_or("velocity", psy::Vec3::Zero());
  }
  if (auto walls = root.find("walls"))  // before the grains: a generator checks its region against them
    for (const JsonNode& w : walls->items()) s.walls.push_back(read_wall(w, materials));
  if (auto particles = root.find("particles")) {
    int default_material = -1;
    if (auto m = particles->find("material")) default_material = material_index(materials, *m);
    if (auto list = particles->find("list"))
      for (const JsonNode& p : list->items()) s.particles.push_back(read_particle(p, default_material, materials));
    if (!particles->has("list") && !particles->has("generate"))
      particles->fail("expected \"list\" and/or \"generate\"");
    listed = s.particles.size();
    if (auto gen = particles->find("generate")) {
      // Generated here, at the edge, so that what follows (memory, overlaps, the solvers) sees
      // every grain, and a generator without room is named by its pointer.
      const psy::GenerateDef g = read_generate(*gen, default_material, materials);
      refuse_region_behind_walls(g, s.walls, gen->at("region"));
      check_memory(grain_case_size(generated_count_estimate(g)), gen->document().file(), gen->pointer(),
                   "about " + std::to_string(generated_count_estimate(g)) + " generated grains");
      try {
        const auto progress = [&](std::size_t placed, std::size_t total) {
          if (!run.quiet) std::cerr << "psy: generated " << placed << " of " << total << " grains\n";
        };
        const std::vector<psy::ParticleDef> extra = generate_particles(g, progress);
        s.particles.insert(s.particles.end(), extra.begin(), extra.end());
      } catch (const std::exception& e) {
        gen->fail(e.what());
      }
    }
  }
  if (auto contact = root.find("contact")) {
    if (!contact->is_object()) contact->fail_expected("an object");
    if (auto gg = contact->find("grain_grain")) s.grain_grain = read_grain_law(*gg, false, materials);
    if (auto gw = contact->find("grain_wall")) s.grain_wall = read_grain_law(*gw, true, materials);
  }
  s.listed_particles = listed;
  refuse_initial_overlaps(s, listed, root.document().file());
  return s;
}

}  // namespace io
