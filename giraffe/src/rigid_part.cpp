// RodModel::rigid at input: the rigid parts of a definition and their checks (rigid_part.hpp).
#include "giraffe/rigid_part.hpp"

#include "disjoint_sets.hpp"
#include "giraffe/partition.hpp"
#include "history.hpp"
#include "rigid_split.hpp"

#include <algorithm>
#include <cstdio>

namespace giraffe {

namespace {

using Path = std::vector<std::variant<std::string, int>>;

bool is_rigid(const ModelDef& def, int r) { return def.rods[static_cast<std::size_t>(r)].model == RodModel::rigid; }

std::string quoted(const ModelDef& def, int r) { return "\"" + def.rods[static_cast<std::size_t>(r)].name + "\""; }

const char* model_name(RodModel m) {
  switch (m) {
    case RodModel::exact: return "exact";
    case RodModel::linear: return "linear";
    case RodModel::automatic: return "auto";
    case RodModel::rigid: return "rigid";
  }
  return "";
}

// A part's rods as words: "rod "a"" or "rod "a" (+3 welded)"
std::string part_name(const ModelDef& def, const std::vector<int>& rods) {
  return "rod " + quoted(def, rods.front()) + (rods.size() > 1 ? " (+" + std::to_string(rods.size() - 1) + " welded)" : "");
}

// What a fixed translation k of a support prescribes: its motion where it moves along k, else
// null (held at 0).
const MotionDef* drive_of(const SupportDef& s, int k) {
  return s.motion && s.motion->amplitude[k] != 0.0 ? &*s.motion : nullptr;
}

bool same_drive(const MotionDef* a, const MotionDef* b, int k) {
  if (a == nullptr || b == nullptr) return a == b;
  return a->amplitude[k] == b->amplitude[k] && same_history(a->history, b->history);
}

std::string drive_text(const MotionDef* m, int k) {
  if (m == nullptr) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g m x ", m->amplitude[k]);
  return buf + history_text(m->history);
}

const char* const kAxis[3] = {"u_x", "u_y", "u_z"};

// The translation of one part from its supports (the first support fixing each component
// defines it; every other one must agree).
void find_drive(const ModelDef& def, RigidPart& part) {
  std::array<Path, 3> first;
  for (int r : part.rods) {
    const RodDef& rod = def.rods[static_cast<std::size_t>(r)];
    for (std::size_t s = 0; s < rod.supports.size(); ++s) {
      const SupportDef& sup = rod.supports[s];
      part.supports += sup.node == kAllNodes ? static_cast<int>(rod.nodes.size()) : 1;
      for (int k = 0; k < 3; ++k) {
        if (!sup.fix[static_cast<std::size_t>(k)]) continue;
        const MotionDef* d = drive_of(sup, k);
        if (first[static_cast<std::size_t>(k)].empty()) {
          first[static_cast<std::size_t>(k)] = {"rods", r, "supports", static_cast<int>(s)};
          part.drive[static_cast<std::size_t>(k)] = d;
          continue;
        }
        if (same_drive(d, part.drive[static_cast<std::size_t>(k)], k)) continue;
        const Path& f = first[static_cast<std::size_t>(k)];
        throw RigidInputError(
            {"rods", r, "supports", static_cast<int>(s)},
            std::string("prescribes ") + kAxis[k] + " = " + drive_text(d, k) + " where support " +
                std::to_string(std::get<int>(f[3])) + " of rod " + quoted(def, std::get<int>(f[1])) + " prescribes " +
                kAxis[k] + " = " + drive_text(part.drive[static_cast<std::size_t>(k)], k) +
                ": the supports of one rigid part (" + part_name(def, part.rods) +
                ") must prescribe the same translation, a rigid one");
      }
    }
  }
}

// With contact.rod_rod: a rigid rod may only be able to touch the rods of its own rigid part.
void check_rod_contact(const ModelDef& def, std::vector<int>& rigid_label) {
  if (!def.rod_rod.enabled) return;
  for (const RodPartition::Part& part : partition_rods(def).parts)
    for (int a : part.rods) {
      if (!is_rigid(def, a)) continue;
      for (int b : part.rods) {
        if (b == a || (is_rigid(def, b) && rigid_label[static_cast<std::size_t>(b)] == rigid_label[static_cast<std::size_t>(a)]))
          continue;
        throw RigidInputError({"contact", "rod_rod"},
                              "rigid rod " + quoted(def, a) + " can touch rod " + quoted(def, b) +
                                  " (within reach of their supports): rod-rod contact acts inside the Newton solve of "
                                  "the rods that touch, and a rigid rod has none; remove /contact/rod_rod, or give " +
                                  quoted(def, a) + " the model \"exact\" or \"linear\"");
      }
    }
}

}  // namespace

std::string RigidInputError::pointer() const {
  std::string p;
  for (const auto& t : path) p += "/" + (std::holds_alternative<int>(t) ? std::to_string(std::get<int>(t)) : std::get<std::string>(t));
  return p;
}

std::vector<RigidPart> rigid_parts(const ModelDef& def) {
  const int n = static_cast<int>(def.rods.size());
  bool any = false;
  for (int r = 0; r < n; ++r) {
    if (!is_rigid(def, r)) continue;
    any = true;
    if (def.rods[static_cast<std::size_t>(r)].initial_velocity.squaredNorm() > 0.0)
      throw RigidInputError({"rods", r, "initial_velocity"},
                            "a rigid rod moves with its supports (v = u'(t)): give it no initial_velocity");
  }
  if (!any) return {};
  DisjointSets sets(n);
  for (std::size_t j = 0; j < def.joints.size(); ++j) {
    const auto& members = def.joints[j].members;
    for (std::size_t k = 1; k < members.size(); ++k) {
      const int a = members[0].rod, b = members[k].rod;
      if (a < 0 || b < 0 || a >= n || b >= n) continue;  // Model and the case reader name the bad index
      if (is_rigid(def, a) != is_rigid(def, b)) {
        const int rigid = is_rigid(def, a) ? a : b, other = rigid == a ? b : a;
        throw RigidInputError({"joints", static_cast<int>(j)},
                              "welds rigid rod " + quoted(def, rigid) + " to rod " + quoted(def, other) + " of model \"" +
                                  model_name(def.rods[static_cast<std::size_t>(other)].model) +
                                  "\": the rods of a weld group are one rigid part or none (a deformable rod welded to "
                                  "it would need the part's motion as its boundary condition); make both \"rigid\", or neither");
      }
      sets.join(a, b);
    }
  }
  std::vector<int> label = sets.labels();
  std::vector<RigidPart> parts;
  for (std::vector<int>& rods : sets.sets()) {
    if (!is_rigid(def, rods.front())) continue;
    RigidPart part;
    part.rods = std::move(rods);
    find_drive(def, part);
    if (part.supports == 0)
      throw RigidInputError({"rods", part.rods.front(), "model"},
                            "a rigid rod follows its supports' motion, and " + part_name(def, part.rods) +
                                " has no support: give it one (a rigid rod that stays put is one with fixed supports)");
    Eigen::Vector3d center;
    const RigidSplit split = part_split(def, part.rods, center);
    const int supported = *std::find_if(part.rods.begin(), part.rods.end(), [&](int r) {
      return !def.rods[static_cast<std::size_t>(r)].supports.empty();
    });
    if (!split.holds())
      throw RigidInputError({"rods", supported, "supports"},
                            "the supports of rigid " + part_name(def, part.rods) + " leave " + split.free_motion() +
                                " free: a rigid part needs supports whose fixed DOFs hold it (a clamped support, or "
                                "pins at three points not on one line)");
    parts.push_back(std::move(part));
  }
  check_rod_contact(def, label);
  return parts;
}

std::vector<std::string> describe_rigid_parts(const ModelDef& def) {
  std::vector<std::string> lines;
  const std::vector<RigidPart> parts = rigid_parts(def);
  for (std::size_t p = 0; p < parts.size() && p < 10; ++p) {
    const RigidPart& part = parts[p];
    std::string motion;
    for (int k = 0; k < 3; ++k)
      if (part.drive[static_cast<std::size_t>(k)] != nullptr)
        motion += (motion.empty() ? "" : ", ") + std::string(kAxis[k]) + " = " + drive_text(part.drive[static_cast<std::size_t>(k)], k);
    lines.push_back("rods.model \"rigid\": " + part_name(def, part.rods) +
                    (motion.empty() ? " stays where it is (its supports are held)"
                                    : " follows the translation its supports prescribe, " + motion) +
                    ", without rotating and without FEM solve (the physics of a rigid body, on request); its " +
                    std::to_string(part.supports) + " supported node(s) share the reactions by least norm");
  }
  if (parts.size() > 10) lines.push_back("rods.model \"rigid\": " + std::to_string(parts.size()) + " rigid parts in all");
  return lines;
}

}  // namespace giraffe
