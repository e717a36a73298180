#pragma once
// The rods' side of the coupled step (coupled_simulation.hpp): giraffe's models, one per
// independent rod group (giraffe/partition.hpp), with what the grain-rod search keeps of each,
// and the case's numbering of their nodes, elements and supports.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "coupling/broad_phase.hpp"
#include "coupling/coupling_def.hpp"
#include "coupling/rod_elements.hpp"
#include "giraffe/model.hpp"

namespace coupling {

struct RodGroup {
  std::vector<int> rods;                 // case rod indices
  std::unique_ptr<giraffe::Model> model;
  std::vector<CandidatePair> pairs;      // this step's candidates (sites: model nodes or elements)
  std::vector<double> radius;            // contact radius per model node
  RodElements elements;                  // the model's elements (geometry "surface")
  std::vector<Eigen::Vector3d> site_centre;  // the broad phase's spheres: nodes or element balls [m]
  std::vector<double> site_radius;           // their radii, the section radius included [m]
  std::vector<Eigen::Vector3d> node_start;   // node positions at the host step's start [m]
  bool time_invariant = true;            // no loads, no prescribed motions: may lag the host
  double last_travel = -1.0;             // largest node travel of the last host step [m]; < 0: none yet
  giraffe::StateCopy undo;               // its state before the step under way (adaptive steps)
  double undo_travel = -1.0;             // last_travel then
};

// The case's numbering (rods in order, each rod's nodes from its start): the result file's
// /rods and /supports.
struct RodNumbering {
  struct NodeRef {
    int group = 0, node = 0;
  };
  std::vector<NodeRef> nodes;              // case node -> (group, model node)
  std::vector<std::vector<int>> elements;  // case elements in case nodes (mixed types: 2-node segments)
  std::vector<int> support_offset;         // first /supports row of each case rod
  int support_count = 0;
};

// The grains as the grain-rod search of the host step under way sees them.
struct GrainRodSearch {
  GrainRodBroadPhase broad;            // the grains binned at mid-step
  std::vector<Eigen::Vector3d> x_mid;  // grain positions at mid-step [m]
  double half_travel = 0.0;            // largest half travel of a grain over the step [m]
};

struct RodSide {
  std::vector<RodGroup> groups;
  RodNumbering numbering;
  GrainRodSearch search;
  double node_radius_max = 0.0;  // [m]
};

// The groups of `rods` (elements for the surface geometry) and the case's numbering.
RodSide build_rod_side(const giraffe::ModelDef& rods, GrainRodGeometry geometry);

}  // namespace coupling
