#pragma once
// The fixed description of a model, built once from its ModelDef (model_build.cpp): rods and
// their sections, the element list, the numbering of nodes into equation nodes and free
// equations, supports and loads, and the scales of the norm floors. Nothing here changes during
// a run; the state that does lives in RodState (rod_state.hpp).

#include "giraffe/model_types.hpp"
#include "giraffe/rigid_part.hpp"
#include "giraffe/section.hpp"
#include "linear_element.hpp"
#include "rigid_split.hpp"

#include <Eigen/Core>

#include <array>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace giraffe {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

/// One element of either order, with its rod and global nodes.
struct ElementRef {
  int rod = 0;
  int order = 2;      ///< node count: 2 or 3
  int index = 0;      ///< into RodState::el2 / el3
  std::vector<int> nodes;  ///< global nodes
  double arc_start = 0.0, arc_end = 0.0;  ///< reference arc length (sum of chords) of its ends along the rod [m]
};

/// A supported node (support reaction entry).
struct SupportEntry {
  int rod = 0;
  int node = 0;       ///< global
  std::array<bool, 6> fix{};
  const MotionDef* motion = nullptr;  ///< into Topology::def (the Topology is never moved: Model holds it by pointer)
};

/// The prescribed state of a rigid part at one time: its translation u(t) - u(0) [m] (static
/// analysis: u at the load factor), velocity and acceleration (zero in statics).
struct RigidMotion {
  Vector3d u = Vector3d::Zero(), v = Vector3d::Zero(), a = Vector3d::Zero();
};

/// A rigid part of the model (RodModel::rigid, rigid_part.hpp), fixed for the run.
struct RigidRuntime {
  RigidPart part;                   ///< its rods and the motions that drive it (into Topology::def)
  std::vector<int> nodes;           ///< global nodes (ascending)
  std::vector<int> equation_nodes;  ///< its equation nodes (ascending, unique) ...
  std::vector<int> representative;  ///< ... and one global node of each
  std::vector<int> supports;        ///< its support entries, in RigidSplit's order
  Vector3d center = Vector3d::Zero();  ///< c of RigidSplit in the reference configuration [m]
  RigidSplit split;
  /// u, v, a at time (static: load factor) t (rigid_step.cpp).
  RigidMotion motion(double t, bool dynamic) const;
};

struct Topology {
  ModelDef def;
  // --- rods, sections
  std::vector<NodeRange> rod_range;
  std::vector<std::unique_ptr<RodSection>> section;  ///< per rod
  std::vector<SectionInertia> inertia;                ///< per rod
  std::vector<double> rod_radius;
  double model_size = 1.0;  ///< [m] bounding-box diagonal of the reference nodes (norm floors)
  double max_axial_stiffness = 0.0;    ///< [N] largest EA (or GA) of the rods (round-off floor of R_u)
  double max_bending_stiffness = 0.0;  ///< [N m^2] largest EI (or GJ) of the rods (round-off floor of R_alpha)
  double min_element_length = 1e300;   ///< [m] shortest reference element chord length
  double axial_transit_time = std::numeric_limits<double>::infinity();  ///< [s] shortest node spacing over the axial
                                       ///< wave speed sqrt(E / rho) (infinite: no mass, or rigid rods only)
  // --- elements and nodes (global) with their equations
  std::vector<ElementRef> elements;
  std::vector<Matrix3d> reference_triad;  ///< per node
  std::vector<Vector3d> reference_x;      ///< per node: reference position X [m]
  LinearForms linear;                     ///< per element: K0, M0 where its rod is RodModel::linear or automatic
  std::vector<double> radius;             ///< contact radius per node
  std::vector<int> dof_node;   ///< node -> equation node (welded nodes share one)
  int equation_nodes = 0;
  std::vector<int> equation;   ///< 6 * equation node + k -> free equation index, or -1 (fixed)
  int free_equations = 0;
  std::vector<std::array<int, 6>> prescribed_motion;  ///< per equation node: support index or -1
  std::vector<SupportEntry> supports;
  std::vector<int> load_node;  ///< LoadDef -> global node
  std::vector<RigidRuntime> rigid;  ///< the rigid parts
  std::vector<int> rigid_of_rod;    ///< per rod: its rigid part, or -1
  std::vector<char> rigid_node;     ///< per global node: 1 on a rigid rod (all six DOFs fixed, no free equation)

  int eq(int node, int k) const { return 6 * dof_node[static_cast<std::size_t>(node)] + k; }
  std::size_t node_count() const { return radius.size(); }
  std::vector<int> all_rods() const;
  /// Absolute round-off floors of the residual norms (force [N], moment [N m]); see topology.cpp.
  std::pair<double, double> roundoff_floors() const;
  /// True when the rods marked in `in_rod` have no gravity, no active load over [t, t + horizon]
  /// and no driven support (their motion is checked by RodState::at_rest).
  bool rods_undriven(const std::vector<char>& in_rod, double t, double horizon) const;
};

/// Factor c of the round-off floors (see Topology::roundoff_floors).
inline constexpr double kRoundoffFactor = 1e3;

}  // namespace giraffe
