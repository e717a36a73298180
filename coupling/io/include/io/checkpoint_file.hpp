#pragma once
// Restart checkpoints in the result file (cases/README.md, "Restart"):
//   /checkpoint/a, /checkpoint/b   two slots, each one psy::StateArchive: every entry a 1-D
//                                  dataset (double, or int64 for counters, indices and flags)
//                                  named by its archive name; attributes time [s], steps,
//                                  frames (the frames written when it was taken), fnv1a64_lanes
//                                  (its FNV-1a digest, checkpoint_file.cpp); every
//                                  non-empty entry chunked with HDF5's Fletcher-32 filter
//   /checkpoint  attribute current: the slot of the newest complete checkpoint
// A checkpoint is written into the other slot and named current only once it is on disk, so a
// run killed while writing one keeps the one before.
#include <optional>
#include <stdexcept>
#include <string>

#include <hdf5.h>

#include "io/json_input.hpp"
#include "psy/state_archive.hpp"

namespace io {

// A file given to --restart that cannot be continued (no checkpoint, not a result file):
// exit status 2.
class RestartError : public InputError {
 public:
  using InputError::InputError;
};

struct Checkpoint {
  psy::StateArchive state;  // "sim/...": the Simulation's; "run/...": the time loop's
  double time = 0.0;           // [s]
  long steps = 0;
  long frames = 0;             // frames of the result file it belongs with
  std::string slot;            // "a" or "b"
};

// The newest checkpoint of an open result file; nothing when it holds none. RestartError (with
// HDF5's reason) when a chunk fails its Fletcher-32, the digest does not match or is missing.
std::optional<Checkpoint> read_checkpoint(hid_t file);
// Deletes the slot other than `current` (a continued run writes its next checkpoint there):
// RestartError when its metadata is damaged, so that a damaged file is refused before the run,
// not when the first checkpoint is due.
void drop_older_checkpoint(hid_t file, const std::string& current);
// Writes `c` into slot c.slot (replacing what was there) and then names it current; flushes.
void write_checkpoint(hid_t file, const Checkpoint& c);

// The case as run (root attributes "case", "case_file" and "code_version") of the result file
// at `path`.
struct StoredCase {
  std::string json, case_file, code_version;
};
StoredCase read_stored_case(const std::string& path);

}  // namespace io
