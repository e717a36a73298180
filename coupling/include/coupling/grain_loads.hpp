#pragma once
// The grain-rod loads on the grains that the coupled step exchanges (coupled_simulation.hpp,
// host_stages.hpp), one buffer per load.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace coupling {

// Loads on the grains from the rods, one per grain in id order: f_str, m_str of Eq. (2-3).
struct GrainLoads {
  std::vector<Eigen::Vector3d> force, moment;
  void assign_zero(std::size_t grains);
  void set_zero();
};

// f_str, m_str around the host step under way [t0, t1] (Fig. 6).
struct GrainRodReactions {
  GrainLoads at_step_start;  // the last host step's: the reaction at x(t0), on the grains now
  GrainLoads at_step_end;    // this host step's, from the rod solve: the reaction at x(t1)
  GrainLoads at_previous_step_start;  // one host step before at_step_start (the substeps' extrapolation)
  GrainLoads at_substep_end;  // extrapolated to a DEM substep's end (Remark 3)
  GrainLoads last_applied;    // those psy ended its last (sub)step with (the trapezoidal work's start)
};

}  // namespace coupling
