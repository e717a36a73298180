#include "coupling/case_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <variant>
#include <sstream>

#include "coupling/initial_overlaps.hpp"
#include "giraffe/reference_geometry.hpp"
#include "giraffe/rigid_part.hpp"
#include "giraffe/section.hpp"
#include "io/run_limits.hpp"

namespace coupling {

using io::JsonNode;

namespace {

giraffe::HistoryDef read_history(const JsonNode& node) {
  giraffe::HistoryDef h;
  const std::string type = node.at("type").one_of({"constant", "ramp", "triangle", "table", "sine"});
  if (type == "constant") {
    h.type = giraffe::HistoryType::constant;
  } else if (type == "ramp") {
    h.type = giraffe::HistoryType::ramp;
    h.start = node.at("start").non_negative();
    h.end = node.at("end").positive();
    if (!(h.end > h.start)) node.at("end").fail_expected("a time after \"start\"");
  } else if (type == "triangle") {
    h.type = giraffe::HistoryType::triangle;
    h.start = node.at("start").non_negative();
    h.peak = node.at("peak").positive();
    h.end = node.at("end").positive();
    if (!(h.peak > h.start)) node.at("peak").fail_expected("a time after \"start\"");
    if (!(h.end > h.peak)) node.at("end").fail_expected("a time after \"peak\"");
  } else if (type == "table") {
    h.type = giraffe::HistoryType::table;
    for (const JsonNode& t : node.at("times").items(2)) h.times.push_back(t.number());
    for (const JsonNode& v : node.at("values").items(2)) h.values.push_back(v.number());
    if (h.times.size() != h.values.size())
      node.at("values").fail_expected("as many values as times (" + std::to_string(h.times.size()) + ")");
    for (std::size_t k = 1; k < h.times.size(); ++k)
      if (!(h.times[k] > h.times[k - 1]))
        node.at("times").items()[k].fail_expected("strictly increasing times");
  } else {
    h.type = giraffe::HistoryType::sine;
    h.frequency = node.at("frequency").positive();
    h.phase = node.number_or("phase", 0.0);
  }
  return h;
}

// "motion": {"type": "sine", "amplitude": [..], "frequency": f} or any history type beside
// "amplitude" (u(t) = amplitude h(t)).
giraffe::MotionDef read_support_motion(const JsonNode& node) {
  giraffe::MotionDef m;
  m.amplitude = node.at("amplitude").position();
  m.history = read_history(node);
  return m;
}

// Node index of an entity on a rod: "at": "start"|"end" or "node": i.
int read_node_ref(const JsonNode& node, int node_count, bool allow_all) {
  const bool has_at = node.has("at"), has_node = node.has("node");
  if (has_at == has_node) node.fail("give exactly one of \"at\" and \"node\"");
  if (has_at) {
    const std::string at = allow_all ? node.at("at").one_of({"start", "end", "all"})
                                     : node.at("at").one_of({"start", "end"});
    if (at == "all") return giraffe::kAllNodes;
    return at == "start" ? 0 : node_count - 1;
  }
  const JsonNode n = node.at("node");
  const int i = n.non_negative_integer();
  if (i >= node_count)
    n.fail_expected("a node index below the rod's node count " + std::to_string(node_count));
  return i;
}

giraffe::SupportDef read_support(const JsonNode& node, int node_count) {
  giraffe::SupportDef s;
  s.node = read_node_ref(node, node_count, true);
  if (auto fix = node.find("fix")) {
    s.fix.fill(false);
    static const std::vector<std::string> dofs{"ux", "uy", "uz", "rx", "ry", "rz"};
    for (const JsonNode& d : fix->items(1)) {
      const std::string name = d.one_of(dofs);
      for (std::size_t k = 0; k < dofs.size(); ++k)
        if (dofs[k] == name) s.fix[k] = true;
    }
  }
  if (auto motion = node.find("motion")) s.motion = read_support_motion(*motion);
  return s;
}

giraffe::SectionDef read_section(const JsonNode& node) {
  giraffe::SectionDef s;
  s.EA = node.at("EA").positive();
  if (node.has("GA")) {
    const JsonNode ga = node.at("GA");
    if (ga.is_array()) {
      const auto items = ga.items(2);
      if (items.size() != 2) ga.fail_expected("a number or an array of 2 numbers");
      s.GA1 = items[0].positive();
      s.GA2 = items[1].positive();
    } else {
      s.GA1 = s.GA2 = ga.positive();
    }
  } else {
    node.fail("missing required key \"GA\"");
  }
  const auto pair = [&](const char* key, double& a, double& b) {
    const JsonNode v = node.at(key);
    if (v.is_array()) {
      const auto items = v.items(2);
      if (items.size() != 2) v.fail_expected("a number or an array of 2 numbers");
      a = items[0].positive();
      b = items[1].positive();
    } else {
      a = b = v.positive();
    }
  };
  pair("EI", s.EI1, s.EI2);
  s.GJ = node.at("GJ").positive();
  s.rhoA = node.at("rhoA").positive();
  pair("rhoI", s.rhoI1, s.rhoI2);
  s.radius = node.at("radius").positive();
  return s;
}

// The nodes of `rod` (its element type set): listed, on an arc or on a straight line.
void read_rod_nodes(const JsonNode& node, giraffe::RodDef& rod) {
  const bool quadratic = rod.element == giraffe::ElementType::quadratic;
  if (node.has("nodes")) {
    if (node.has("from") || node.has("to") || node.has("elements") || node.has("arc"))
      node.fail("give either \"nodes\" or \"from\"/\"to\"/\"elements\", not both");
    const JsonNode nodes = node.at("nodes");
    for (const JsonNode& x : nodes.items(quadratic ? 3 : 2)) rod.nodes.push_back(x.position());
    if (quadratic && rod.nodes.size() % 2 == 0)
      nodes.fail_expected("an odd number of nodes for quadratic elements (mid-nodes included)");
  } else if (auto arc = node.find("arc")) {
    if (node.has("to")) node.fail("give either \"to\" or \"arc\", not both");
    const psy::Vec3 from = node.at("from").position();
    const psy::Vec3 center = arc->at("center").position();
    const psy::Vec3 axis = arc->at("axis").unit_vec3();
    if (!((from - center).cross(axis).norm() > 0.0))
      arc->at("center").fail_expected("a centre off the axis line through \"from\"");
    const double angle = arc->at("angle").positive() * std::numbers::pi / 180.0;
    rod.nodes = giraffe::arc_nodes(from, center, axis, angle, node.at("elements").positive_integer(),
                                   rod.element);
  } else {
    const psy::Vec3 from = node.at("from").position();
    const psy::Vec3 to = node.at("to").position();
    if (!((to - from).norm() > 0.0)) node.at("to").fail_expected("a point different from \"from\"");
    const JsonNode count = node.at("elements");
    const int elements = count.positive_integer();
    // Bounded before the nodes are allocated: the node count must fit an int, the model memory.
    const long long nodes = static_cast<long long>(elements) * (quadratic ? 2 : 1) + 1;
    if (nodes > std::numeric_limits<int>::max())
      count.fail_expected("at most " + std::to_string((std::numeric_limits<int>::max() - 1) / (quadratic ? 2 : 1)) +
                          " elements (the node count must fit a 32-bit integer)");
    io::check_memory(rod_case_size(static_cast<double>(nodes), 0.0), count.document().file(),
                          count.pointer(), std::to_string(nodes) + " rod nodes");
    rod.nodes = giraffe::straight_nodes(from, to, elements, rod.element);
  }
  for (std::size_t k = 1; k < rod.nodes.size(); ++k)
    if (!((rod.nodes[k] - rod.nodes[k - 1]).norm() > 0.0))
      node.at("nodes").items()[k].fail_expected("a node distinct from the previous one");

}

// A rod must be longer than it is thick (Sect. 3), with section constants a double holds.
void check_rod_section(const JsonNode& node, const giraffe::RodDef& rod,
                       const std::vector<giraffe::MaterialDef>& materials) {
  double length = 0.0;
  for (std::size_t k = 1; k < rod.nodes.size(); ++k) length += (rod.nodes[k] - rod.nodes[k - 1]).norm();
  const double thickness = rod.section ? 2.0 * rod.section->radius : rod.diameter;
  if (!(thickness < length)) {
    const JsonNode where = rod.section ? node.at("section").at("radius") : node.at("diameter");
    std::ostringstream msg;
    msg << "a rod " << thickness << " m thick on a length of " << length
        << " m is not a rod: beam theory (Sect. 3) needs a rod longer than it is thick";
    where.fail(msg.str());
  }
  {
    const giraffe::SectionDef c = giraffe::section_constants(rod, materials);
    for (const double v : {c.EA, c.GA1, c.GA2, c.EI1, c.EI2, c.GJ, c.rhoA, c.rhoI1, c.rhoI2})
      if (!(v > 0.0) || !std::isfinite(v)) {
        std::ostringstream msg;
        msg << "the section constants EA = " << c.EA << " N, EI = " << c.EI1 << " N m^2, rhoA = " << c.rhoA
            << " kg/m leave the range of a double (E, density and diameter too small or too large together)";
        (rod.section ? node.at("section") : node.at("diameter")).fail(msg.str());
      }
  }
}

giraffe::RodDef read_rod(const JsonNode& node, std::size_t index,
                         const std::vector<psy::MaterialDef>& materials,
                         const std::vector<giraffe::MaterialDef>& rod_materials) {
  giraffe::RodDef rod;
  rod.name = node.has("name") ? node.at("name").string() : "rod" + std::to_string(index);
  if (rod.name.empty()) node.at("name").fail_expected("a non-empty name");
  rod.element = node.has("element") && node.at("element").one_of({"linear", "quadratic"}) == "linear"
                    ? giraffe::ElementType::linear
                    : giraffe::ElementType::quadratic;
  read_rod_nodes(node, rod);
  if (node.has("section")) {
    if (node.has("material") || node.has("diameter"))
      node.fail("give either \"section\" or \"material\" with \"diameter\", not both");
    rod.section = read_section(node.at("section"));
  } else {
    rod.material = io::material_index(materials, node.at("material"));
    rod.diameter = node.at("diameter").positive();
  }
  rod.shear_factor = node.positive_or("shear_factor", 1.0);
  check_rod_section(node, rod, rod_materials);
  const std::optional<JsonNode> hint = node.find("triad_hint");
  if (hint) rod.triad_hint = hint->unit_vec3();
  try {
    giraffe::nodal_triads(rod.nodes, rod.element, rod.triad_hint);
  } catch (const std::invalid_argument&) {
    if (hint) hint->fail_expected("a direction not parallel to the rod's axis at any node");
    node.at("nodes").fail("a quadratic element folds back on itself (its mid-node's tangent vanishes)");
  }
  const int node_count = static_cast<int>(rod.nodes.size());
  if (auto supports = node.find("supports"))
    for (const JsonNode& s : supports->items()) rod.supports.push_back(read_support(s, node_count));
  if (auto r = node.find("rayleigh")) {
    rod.rayleigh.alpha = r->non_negative_or("alpha", 0.0);
    rod.rayleigh.beta = r->non_negative_or("beta", 0.0);
  }
  rod.initial_velocity = node.vec3_or("initial_velocity", psy::Vec3::Zero());
  // "auto" (the default): automatic, made exact before the run where the linear estimate passes
  // the limit (coupling::choose_rod_models)
  // (checked with its supports and welds by check_rigid_rods)
  const std::string model = node.has("model") ? node.at("model").one_of({"exact", "linear", "rigid", "auto"}) : "auto";
  rod.model = model == "exact"    ? giraffe::RodModel::exact
              : model == "linear" ? giraffe::RodModel::linear
              : model == "rigid"  ? giraffe::RodModel::rigid
                                  : giraffe::RodModel::automatic;
  rod.linear_limit = node.positive_or("linear_limit", giraffe::kDefaultLinearLimit);
  return rod;
}

giraffe::SolverDef read_solver(const JsonNode& node) {
  giraffe::SolverDef s;
  if (auto a = node.find("analysis"))
    s.analysis = a->one_of({"static", "dynamic"}) == "static" ? giraffe::Analysis::static_analysis
                                                              : giraffe::Analysis::dynamic;
  s.increments = node.positive_integer_or("increments", s.increments);
  if (auto nm = node.find("newmark")) {
    s.newmark.beta = nm->positive_or("beta", s.newmark.beta);
    s.newmark.gamma = nm->positive_or("gamma", s.newmark.gamma);
    if (auto rho = nm->find("rho_inf")) s.newmark.rho_inf = rho->in_range(0.0, 1.0);
    if (s.newmark.gamma < 0.5) nm->at("gamma").fail_expected("gamma >= 0.5 (unconditionally unstable below)");
    if (s.newmark.beta < 0.25 * (s.newmark.gamma + 0.5) * (s.newmark.gamma + 0.5) - 1e-12 &&
        nm->has("beta"))
      nm->at("beta").fail_expected("beta >= (gamma + 1/2)^2 / 4 (the unconditionally stable range)");
  }
  if (auto nt = node.find("newton")) {
    s.newton.force_tolerance = nt->positive_or("force_tolerance", s.newton.force_tolerance);
    s.newton.moment_tolerance = nt->positive_or("moment_tolerance", s.newton.force_tolerance);
    s.newton.increment_tolerance = nt->positive_or("increment_tolerance", s.newton.increment_tolerance);
    s.newton.max_iterations = nt->positive_integer_or("max_iterations", s.newton.max_iterations);
    if (auto r = nt->find("reuse_factorization")) {
      if (!r->is_string() && !r->raw().is_boolean()) r->fail_expected("true, false or \"auto\"");
      if (r->is_string()) {
        r->one_of({"auto"});
        s.newton.reuse_factorization = giraffe::ReuseFactorization::automatic;
      } else {
        s.newton.reuse_factorization =
            r->boolean() ? giraffe::ReuseFactorization::always : giraffe::ReuseFactorization::never;
      }
    }
  }
  if (auto p = node.find("predictor")) {
    const std::string v = p->one_of({"auto", "zero", "extrapolated"});
    s.predictor = v == "zero" ? giraffe::Predictor::zero
                : v == "extrapolated" ? giraffe::Predictor::extrapolated : giraffe::Predictor::automatic;
  }
  s.min_dt = node.non_negative_or("min_dt", s.min_dt);
  s.max_rotation_increment = node.positive_or("max_rotation_increment", s.max_rotation_increment);
  if (auto ls = node.find("linear_solver"))
    s.linear_solver = ls->one_of({"klu", "umfpack"}) == "umfpack" ? giraffe::LinearSolverType::umfpack
                                                                 : giraffe::LinearSolverType::klu;
  return s;
}

// Finds a rod by name; `node` is where the name was given.
int rod_index(const std::vector<giraffe::RodDef>& rods, const JsonNode& node) {
  const std::string name = node.string();
  for (std::size_t i = 0; i < rods.size(); ++i)
    if (rods[i].name == name) return static_cast<int>(i);
  node.fail_expected("the name of a rod under /rods");
}

giraffe::WeldDef read_joint(const JsonNode& node, const std::vector<giraffe::RodDef>& rods) {
  giraffe::WeldDef w;
  for (const JsonNode& m : node.at("weld").items(2)) {
    giraffe::WeldDef::Member member;
    member.rod = rod_index(rods, m.at("rod"));
    member.node = read_node_ref(m, static_cast<int>(rods[member.rod].nodes.size()), false);
    w.members.push_back(member);
  }
  const auto position = [&](const giraffe::WeldDef::Member& m) {
    return rods[static_cast<std::size_t>(m.rod)].nodes[static_cast<std::size_t>(m.node)];
  };
  const auto members = node.at("weld").items();
  for (std::size_t k = 1; k < w.members.size(); ++k)
    if (!giraffe::weld_nodes_meet(position(w.members[0]), position(w.members[k]))) {
      std::ostringstream msg;
      const Eigen::IOFormat vec(Eigen::StreamPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "[", "]");
      msg << "node " << w.members[k].node << " of rod \"" << rods[static_cast<std::size_t>(w.members[k].rod)].name
          << "\" at " << position(w.members[k]).transpose().format(vec) << " does not meet node "
          << w.members[0].node << " of rod \"" << rods[static_cast<std::size_t>(w.members[0].rod)].name
          << "\" at " << position(w.members[0]).transpose().format(vec) << ": welded nodes must coincide";
      members[k].fail(msg.str());
    }
  return w;
}

giraffe::LoadDef read_load(const JsonNode& node, const std::vector<giraffe::RodDef>& rods) {
  giraffe::LoadDef l;
  l.rod = rod_index(rods, node.at("rod"));
  l.node = read_node_ref(node, static_cast<int>(rods[l.rod].nodes.size()), false);
  l.force = node.vec3_or("force", psy::Vec3::Zero());
  l.moment = node.vec3_or("moment", psy::Vec3::Zero());
  if (!node.has("force") && !node.has("moment")) node.fail("a load needs \"force\" and/or \"moment\"");
  if (auto h = node.find("history")) l.history = read_history(*h);
  return l;
}

GrainRodContactDef read_grain_rod(const JsonNode& node) {
  GrainRodContactDef c;
  if (auto g = node.find("geometry")) {
    c.geometry_given = true;
    c.geometry = g->one_of({"surface", "node_spheres"}) == "surface" ? GrainRodGeometry::surface
                                                                      : GrainRodGeometry::node_spheres;
  }
  if (auto p = node.find("penalty")) {
    if (p->is_string()) {
      p->one_of({"auto"});
    } else {
      c.penalty_auto = false;
      c.penalty = p->positive();
    }
  }
  if (auto d = node.find("damping")) {
    if (d->is_string()) {
      d->one_of({"auto"});
      c.damping_auto = true;
    } else {
      c.damping = d->non_negative();
    }
  }
  c.damping_ratio = node.non_negative_or("damping_ratio", 0.0);
  if (c.damping_auto && !node.has("damping_ratio"))
    node.at("damping").fail("\"damping\": \"auto\" needs \"damping_ratio\" beside it (Eq. 10)");
  c.friction = node.non_negative_or("friction", 0.0);
  c.slip_velocity = node.positive_or("slip_velocity", c.slip_velocity);
  return c;
}

// RodModel::rigid's rules (giraffe/rigid_part.hpp), reported at the value they concern.
void check_rigid_rods(const JsonNode& root, const giraffe::ModelDef& m) {
  try {
    giraffe::rigid_parts(m);
  } catch (const giraffe::RigidInputError& e) {
    std::optional<JsonNode> node = root;
    for (const auto& step : e.path)
      node = std::holds_alternative<int>(step) ? node->items()[static_cast<std::size_t>(std::get<int>(step))]
                                               : node->at(std::get<std::string>(step));
    node->fail(e.what());
  }
}

}  // namespace

giraffe::ModelDef read_rod_model(const JsonNode& root, const std::vector<psy::MaterialDef>& materials) {
  giraffe::ModelDef m;
  // the elastic part of each material (giraffe::MaterialDef)
  for (const psy::MaterialDef& mat : materials)
    m.materials.push_back({mat.name, mat.youngs_modulus, mat.poisson_ratio, mat.density});
  if (auto rods = root.find("rods")) {
    const auto items = rods->items(1);
    std::map<std::string, std::string> names;  // name -> pointer of its first use
    for (std::size_t i = 0; i < items.size(); ++i) {
      m.rods.push_back(read_rod(items[i], i, materials, m.materials));
      const auto [it, fresh] = names.emplace(m.rods.back().name, items[i].pointer());
      if (!fresh) items[i].fail("rod name \"" + it->first + "\" is already used at " + it->second);
    }
  }
  if (auto joints = root.find("joints"))
    for (const JsonNode& j : joints->items()) m.joints.push_back(read_joint(j, m.rods));
  if (auto loads = root.find("loads"))
    for (const JsonNode& l : loads->items()) m.loads.push_back(read_load(l, m.rods));
  m.gravity = root.acceleration_or("gravity", psy::Vec3::Zero());
  if (auto contact = root.find("contact")) {
    if (auto rr = contact->find("rod_rod")) {
      m.rod_rod.enabled = true;
      m.rod_rod.penalty = rr->at("penalty").positive();
      m.rod_rod.damping = rr->non_negative_or("damping", 0.0);
      m.rod_rod.self_contact = rr->boolean_or("self_contact", true);
    }
  }
  if (auto solver = root.find("solver")) m.solver = read_solver(*solver);
  check_rigid_rods(root, m);
  return m;
}

CaseDef read_case(const JsonNode& root, const io::RunDef& run_in) {
  CaseDef c;
  c.run = run_in;
  const auto materials = io::read_materials(root);
  c.rods = read_rod_model(root, materials);
  c.has_rods = !c.rods.rods.empty();
  if (c.rods.solver.analysis == giraffe::Analysis::static_analysis) {
    if (c.run.has_time) root.at("time").fail("a static analysis has no time: give /solver/increments instead");
    c.run.end = 1.0;
    c.run.dt = 1.0 / c.rods.solver.increments;
    c.run.output_interval = c.run.dt;
  } else if (!c.run.has_time) {
    root.at("time");  // "missing required key"
  }
  c.scene = io::read_scene(root, materials, c.run);
  c.has_particles = root.has("particles");
  if (auto contact = root.find("contact"))
    if (auto gr = contact->find("grain_rod")) c.grain_rod = read_grain_rod(*gr);
  if (auto cp = root.find("coupling")) {
    if (auto k = cp->find("dem_substeps"); k && k->is_string()) {
      k->one_of({"auto"});
      c.stepping.dem_substeps_auto = true;
    } else {
      c.stepping.dem_substeps = cp->positive_integer_or("dem_substeps", 1);
    }
    c.stepping.fem_substeps = cp->positive_integer_or("fem_substeps", 1);
    if ((c.stepping.dem_substeps > 1 || c.stepping.dem_substeps_auto) && c.stepping.fem_substeps > 1)
      cp->fail("give dem_substeps or fem_substeps, not both above 1");
  }
  if (auto time = root.find("time"))
    if (auto tol = time->find("tolerance")) {  // error-controlled steps (step_control.hpp)
      c.stepping.tolerance = tol->positive();
      if (!c.has_rods) tol->fail("the step error is the rods' (Zienkiewicz-Xie): a case without rods has none");
      if (c.run.dt_auto) tol->fail("needs /time/dt as a number: the largest step the controller may take");
      if (c.stepping.fem_substeps > 1) tol->fail("give /time/tolerance or /coupling/fem_substeps, not both");
    }
  if (!c.has_rods && !c.has_particles) root.fail("a case needs \"particles\", \"rods\" or both");
  // "dt": "auto" without grains: refused where the steps are resolved (resolve_steps), for cases
  // built in code as for case files
  refuse_initial_grain_rod_overlaps(c, root.document().file());
  return c;
}

}  // namespace coupling

namespace coupling {

io::CaseSize rod_case_size(double nodes, double supports) {
  io::CaseSize size;
  size.other_bytes = kBytesPerRodNode * nodes;
  // position, rotation and velocity of every rod node; six reaction components per support
  size.other_frame_values = 9.0 * nodes + 6.0 * supports;
  size.other_basis = std::to_string(static_cast<long>(kBytesPerRodNode)) + " B per rod node";
  return size;
}

io::CaseSize case_size(const CaseDef& def) {
  double nodes = 0.0, supports = 0.0;
  for (const giraffe::RodDef& rod : def.rods.rods) {
    nodes += static_cast<double>(rod.nodes.size());
    for (const giraffe::SupportDef& s : rod.supports)
      supports += s.node == giraffe::kAllNodes ? static_cast<double>(rod.nodes.size()) : 1.0;
  }
  io::CaseSize size = rod_case_size(nodes, supports);
  size.grains = def.scene.particles.size();
  size.substeps = std::max(def.stepping.dem_substeps, def.stepping.fem_substeps);
  return size;
}

}  // namespace coupling
