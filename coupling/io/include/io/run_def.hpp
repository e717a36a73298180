#pragma once
#include <string>

#include "io/energy_guard.hpp"

namespace io {

// Settings of a run, independent of the physics: `description`, `time`, `output`.
struct RunDef {
  std::string case_file;         // the case as named on the command line (for messages)
  std::string description;
  double end = 0.0;              // /time/end [s] (static analyses: pseudo-time 1)
  double dt = 0.0;               // /time/dt [s]; 0 when "auto"
  bool dt_auto = false;          // /time/dt == "auto": Eq. (37), t_c / 20
  double output_interval = 0.0;  // /time/output_interval [s]; default: end / 100
  std::string output_file;       // /output/file; default: the case name with .h5; "": none (--no-output)
  double impact_velocity = 0.0;  // /time/impact_velocity [m/s]: v_rel of Eq. (37); 0 -> estimated
  bool has_time = false;         // /time was given (static rod analyses may leave it out)
  double energy_guard = kDefaultEnergyGuard;  // /solver/energy_guard (energy_guard.hpp); 0: off
  // /output/checkpoint_interval [s] of simulated time between restart checkpoints; 0: none.
  // Absent or "auto" (checkpoint_auto): auto_checkpoint_interval(), false: none.
  double checkpoint_interval = 0.0;
  bool checkpoint_auto = false;
  bool quiet = false;  // --quiet: no progress lines while the case is set up (not from the case)
};

}  // namespace io
