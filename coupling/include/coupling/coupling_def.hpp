#pragma once
// Plain definitions of the grain-rod interaction (Sect. 4) and the coupled step (Sect. 5),
// and of a whole case as the host reads it.
#include <optional>

#include "giraffe/model_def.hpp"
#include "io/scene_reader.hpp"
#include "psy/scene_def.hpp"

namespace coupling {

// contact/grain_rod/geometry: what a grain touches.
//   surface:      the tube of the section radius around each element's interpolated centreline
//                 (grain_rod_surface.hpp): the contact does not depend on the mesh.
//   node_spheres: a sphere of the section radius on every FE node (Sect. 4, Fig. 5), the paper's
//                 model, with ridges between the spheres.
enum class GrainRodGeometry { surface, node_spheres };

// contact/grain_rod: penalty contact between grains and rods (Eq. 24-36).
struct GrainRodContactDef {
  GrainRodGeometry geometry = GrainRodGeometry::surface;
  bool geometry_given = false;  // the case names it (the run's first line says "the default" otherwise)
  bool penalty_auto = true;   // "penalty": "auto" -> Hertz stiffness of a typical pair at 5 %
  double penalty = 0.0;       //   penetration of its effective radius, as a linear spring (Sect. 6)
  bool damping_auto = false;  // "damping": "auto" -> Eq. (10) at 5 % penetration with damping_ratio
  double damping = 0.0;       // c_n of Eq. (34) [N s/m]
  double damping_ratio = 0.0; // xi used by "damping": "auto"
  double friction = 0.0;      // mu_d; 0 = frictionless as in the paper
  double slip_velocity = 1e-3; // "slip_velocity" [m/s]: regularisation of the friction direction
};

// Remark 3: step sizes of the two solvers; at most one of the two is > 1 (both 1 by default:
// the same step). dem_substeps = k: time.dt is the FEM step and psy takes k steps of dt / k
// inside it. fem_substeps = k: time.dt is the DEM step and giraffe takes k steps of dt / k
// inside it, the grains moving linearly over them.
struct SteppingDef {
  int dem_substeps = 1;  // /coupling/dem_substeps: DEM steps per FEM step
  // "auto": the fewest that keep psy's step at or below its own Eq. (37) step (resolve_case)
  bool dem_substeps_auto = false;
  int fem_substeps = 1;  // /coupling/fem_substeps: FEM steps per DEM step
  // /time/tolerance: local error per step that chooses the host step (step_control.hpp); 0:
  // fixed /time/dt
  double tolerance = 0.0;
};

// A whole case as read by the host.
struct CaseDef {
  io::RunDef run;
  psy::SceneDef scene;                 // grains, walls (may hold no particles)
  giraffe::ModelDef rods;              // may hold no rods
  std::optional<GrainRodContactDef> grain_rod;  // absent -> defaults when both grains and rods exist
  SteppingDef stepping;
  bool has_particles = false;
  bool has_rods = false;
};

}  // namespace coupling
