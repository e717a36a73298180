#pragma once
// One HDF5 result file per run, laid out as in case-format.md, with an XDMF sidecar.
// Static datasets and root attributes are written first; then every frame is appended to its
// series, and the file is flushed after the first frame and then at most once a second of wall
// time (metadata cache evictions are off, so nothing reaches the disk between flushes): a run
// killed at any instant leaves a file that opens and holds every frame completed up to the last
// flush, /time telling how many. `finish()` flushes and records wall time, step count and status.
// The file is built under `<path>.partial` and renamed to `path` by begin_frames(), once its
// layout and attributes are on disk: a run killed before that leaves any earlier file at `path`
// untouched, and one killed after leaves a file that opens. A FileLock is held throughout.
// Restart (checkpoint_file.hpp): write_checkpoint() keeps the state the next step needs; a
// ResultFile opened with ContinueRun goes on in the same file from its newest checkpoint.
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <hdf5.h>

#include "io/checkpoint_file.hpp"
#include "io/errors.hpp"
#include "io/file_lock.hpp"
#include "io/xdmf.hpp"

namespace io {

class ResultFile {
 public:
  // Takes the lock of `path` and creates `<path>.partial`; OutputError (with the operating
  // system's reason) when either fails.
  explicit ResultFile(const std::string& path);
  // Continues the run in the existing result file `path` from its newest checkpoint
  // (--restart): takes the lock and opens it; add_series then opens each series and cuts it
  // back to the checkpoint's frames, write_static keeps what is there, begin_frames marks the
  // run running again. RestartError (with the reason) when the file holds no checkpoint,
  // or one that fails its checksums, or cannot be read.
  struct ContinueRun {};
  ResultFile(const std::string& path, ContinueRun);
  // No result file (--no-output, -o /dev/null): every call is accepted and nothing is written.
  struct Discard {};
  explicit ResultFile(Discard);
  ~ResultFile();
  ResultFile(const ResultFile&) = delete;
  ResultFile& operator=(const ResultFile&) = delete;

  const std::string& path() const { return path_; }  // empty: Discard
  bool discarding() const { return discard_; }
  long frames() const { return frames_; }
  // After begin_frames(): whether a file at `path` was replaced.
  bool replaced() const { return replaced_; }

  // Before begin_frames():
  void set_attribute(const std::string& name, const std::string& value);
  void write_static(const std::string& dataset, const std::vector<hsize_t>& dims, const double* data);
  void write_static(const std::string& dataset, const std::vector<hsize_t>& dims, const long long* data);
  // A dataset that grows by one frame at a time: shape [F, frame_dims...].
  void add_series(const std::string& dataset, const std::vector<hsize_t>& frame_dims);
  // The sidecar's geometry (written beside the file as <stem>.xmf).
  void add_xdmf_grid(const XdmfGrid& grid) { layout_.push_back(grid); }
  // Writes the summary placeholders, flushes, and renames the file into place.
  void begin_frames();

  // During frames: fill every series, then end_frame(time) (appends /time at the next flush).
  void append(const std::string& dataset, const double* data);
  void end_frame(double time);

  // The checkpoint the run continues from (ContinueRun only).
  const Checkpoint& restart_point() const { return *restart_; }
  // Appends one line to the root attribute "restarts" (where each continued run came from).
  void note_restart(const std::string& line);
  // During frames: flushes every frame so far, then stores `state` as the newest checkpoint
  // (checkpoint_file.hpp), taken after step `steps` at `time`.
  void write_checkpoint(psy::StateArchive state, double time, long steps);

  // Closes the file and stores wall_time [s], steps and status ("completed", "diverged", ...).
  void finish(double wall_time, long steps, const std::string& status);

 private:
  struct Series {
    hid_t id = -1;
    std::vector<hsize_t> frame_dims;
    hsize_t frame_size = 1;
    long written = 0;
  };
  // ContinueRun: the newest checkpoint and the /time it keeps; RestartError naming the fault.
  void open_restart_point();
  // ContinueRun: opens the series `dataset` of the run continued and cuts it back to the
  // checkpoint's frames (`s`: its layout in this case).
  void reopen_series(const std::string& dataset, Series s);
  void write_xdmf_sidecar();
  // The XDMF sidecar's views of frame `frame` of every grid's series (xdmf.hpp).
  void add_frame_views(long frame);
  void write_static_typed(const std::string& dataset, const std::vector<hsize_t>& dims, hid_t type,
                          const void* data);
  // data, then the pending /time entries, then (unless told not to) the sidecar
  void flush_frames(bool sidecar = true);
  void close_all();

  std::string path_;
  std::optional<FileLock> lock_;  // held until the file is closed (declared first, released last)
  bool discard_ = false;
  std::string partial_;  // the name until begin_frames()
  bool renamed_ = false, replaced_ = false;
  hid_t file_ = -1;
  std::map<std::string, Series> series_;
  std::vector<double> times_;          // flushed frames
  std::vector<double> pending_times_;  // frames ended since the last flush
  long frames_ = 0;
  bool appending_ = false;
  XdmfLayout layout_;
  std::optional<Checkpoint> restart_;  // ContinueRun: the checkpoint continued from
  std::string checkpoint_slot_;        // slot of the newest checkpoint ("": none yet)
  std::chrono::steady_clock::time_point last_flush_{};
};

}  // namespace io
