#pragma once
// Bounds a case must meet before anything large is allocated or any step is taken (README,
// "Limits"): its memory estimate against the machine's memory, its step count against the
// resolution of the clock t += dt, and its steps, frames and result-file size against
// documented limits that `--force` lifts.
#include <cstddef>
#include <string>
#include <vector>

#include "io/run_def.hpp"

namespace io {

// What a case holds, for the estimates: its grains, and what a host adds (its rods).
struct CaseSize {
  std::size_t grains = 0;          // listed and generated
  double other_bytes = 0.0;        // resident memory of the rest [B]
  double other_frame_values = 0.0; // doubles per frame of the rest
  std::string other_basis;         // how other_bytes was estimated ("16384 B per rod node")
  double substeps = 1.0;           // steps of the finer solver per step of the run (Remark 3)
};

inline CaseSize grain_case_size(std::size_t grains) {
  CaseSize s;
  s.grains = grains;
  return s;
}

// Resident memory per grain: the largest measured peak, 1.5 KiB (cases/README.md, "Limits"),
// with a third more as margin.
inline constexpr double kBytesPerGrain = 2048.0;
// Documented limits lifted by --force.
inline constexpr double kMaxSteps = 1e9;
inline constexpr double kMaxFrames = 1e5;  // the XDMF sidecar lists every frame at each flush
inline constexpr double kMaxResultBytes = 50.0 * 1024 * 1024 * 1024;
// Never lifted: beyond 2^40 steps t += dt drifts by more than 2^-13 of the run.
inline constexpr double kClockSteps = 1099511627776.0;

// Smallest step [s]: it stays a normal double through the cut-backs (min_dt = dt / 1024) and
// any substep split.
inline constexpr double kSmallestStep = 1e-280;

double memory_estimate(const CaseSize& size);  // [bytes]
double machine_memory();                       // physical memory [bytes]

// Throws CaseError at `pointer` of `file` when `size` alone would need more than the machine's
// memory; `what` names it ("10000001 grains").
void check_memory(const CaseSize& size, const std::string& file, const std::string& pointer,
                  const std::string& what);

// The run as it will go with step dt: the frame interval it uses (at least dt) and the lines
// it prints about its choices.
struct RunPlan {
  double output_interval = 0.0;
  std::vector<std::string> notes;
};

// Steps, frames and result-file size of `run` with step `dt` (the step the simulation chose):
// CaseError at /time/dt or /time/output_interval past a limit (steps, frames, file size unless
// `force`; the clock always). A frame interval below the step is rounded up to the step.
RunPlan plan_run(const RunDef& run, double dt, const CaseSize& size, bool force);

}  // namespace io
