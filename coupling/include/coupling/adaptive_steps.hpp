#pragma once
// The state of error-controlled host steps (/time/tolerance, adaptive_step.cpp): the
// controller, the step under judgement and what a rejected step returns to.
#include <limits>
#include <optional>

#include "coupling/grain_loads.hpp"
#include "coupling/grain_side.hpp"
#include "coupling/step_control.hpp"
#include "psy/state_archive.hpp"

namespace coupling {

// The grains' side of the state before the step under way (each rod group keeps its own,
// RodGroup::undo).
struct StepUndo {
  psy::StateArchive world;  // psy's whole state
  GrainRodReactions reactions;
  GrainBooks books;
};

struct AdaptiveSteps {
  std::optional<StepControl> control;  // null: fixed steps
  double stop = 0.0;             // the next frame time or the run's end: a step ends at or before it
  double last_h = 0.0;           // the last host step kept [s] (0: none)
  double last_step_taken = 0.0;  // the step under judgement [s]
  double contact_cap = std::numeric_limits<double>::infinity();  // longest step with grain-rod candidates [s]
  StepUndo undo;
};

}  // namespace coupling
