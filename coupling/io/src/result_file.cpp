#include "io/result_file.hpp"

#include "hdf5_util.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>

namespace io {

using namespace detail;


namespace {

// The file access properties of a result file, written or continued.
hid_t result_file_access() {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  // Metadata reaches the disk only at our flushes, never by eviction in between, so the file
  // on disk always is the state of the last completed frame.
  H5AC_cache_config_t cache;
  cache.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  H5Pget_mdc_config(fapl, &cache);
  cache.evictions_enabled = false;
  cache.incr_mode = H5C_incr__off;
  cache.flash_incr_mode = H5C_flash_incr__off;
  cache.decr_mode = H5C_decr__off;
  H5Pset_mdc_config(fapl, &cache);
  // The case JSON of a large scene exceeds the 64 KiB of a compact attribute: the 1.8 format
  // with dense attribute storage on the root group lifts the limit. The XDMF sidecar's frame
  // views are virtual datasets, a 1.10 object: everything else stays in the 1.8 format.
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V110);
  // No file lock: ParaView, h5py and the scripts may read a running result (every flush leaves a
  // consistent file; a reader sees the frames up to the last one, /time telling how many).
  H5Pset_file_locking(fapl, false, true);
  // Closing the file closes every object still open in it: an error thrown between an open and
  // its close (a damaged file) leaves nothing for the library's exit handler, which would
  // otherwise walk the damaged metadata again.
  H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
  return fapl;
}

}  // namespace

ResultFile::ResultFile(Discard) : discard_(true), renamed_(true) {}

ResultFile::ResultFile(const std::string& path)
    : path_(path), lock_(std::in_place, path), partial_(path + ".partial") {
  start_hdf5();
  const hid_t fapl = result_file_access();
  const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_attr_phase_change(fcpl, 0, 0);
  errno = 0;
  file_ = H5Fcreate(partial_.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
  const int err = errno;
  H5Pclose(fcpl);
  H5Pclose(fapl);
  if (file_ < 0)
    throw OutputError("cannot create the result file " + partial_ +
                      (err ? std::string(": ") + std::strerror(err) : std::string()));
  add_series("time", {});
}

ResultFile::ResultFile(const std::string& path, ContinueRun)
    : path_(path), lock_(std::in_place, path), renamed_(true) {
  start_hdf5();
  const hid_t fapl = result_file_access();
  errno = 0;
  file_ = H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl);
  const std::string unopened = file_ < 0 ? open_reason(path_) : std::string();
  H5Pclose(fapl);
  if (file_ < 0) throw RestartError("--restart " + path_ + ": cannot open it as a result file: " + unopened);
  try {
    open_restart_point();
  } catch (const OutputError& e) {  // a damaged file is bad input, not an output fault
    throw RestartError("--restart " + path_ + ": cannot read it: " + e.what());
  } catch (const RestartError& e) {
    throw RestartError("--restart " + path_ + ": " + e.what());
  }
  add_series("time", {});
}

void ResultFile::open_restart_point() {
  restart_ = read_checkpoint(file_);
  if (!restart_)
    throw RestartError("the file holds no checkpoint (the run was killed before its first, or ran "
                       "with /output/checkpoint_interval false)");
  checkpoint_slot_ = restart_->slot;
  drop_older_checkpoint(file_, checkpoint_slot_);
  frames_ = restart_->frames;
  // /time of the frames kept (flushed after their data: at least restart_->frames long)
  const hid_t id = check_id(H5Dopen2(file_, "time", H5P_DEFAULT), "opening /time");
  const hid_t space = H5Dget_space(id);
  const hssize_t stored = H5Sget_simple_extent_npoints(space);
  H5Sclose(space);
  if (stored < frames_ || frames_ < 0) {
    H5Dclose(id);
    throw RestartError("/time holds " + std::to_string(stored) + " frames, fewer than the checkpoint's " +
                       std::to_string(frames_));
  }
  std::vector<double> all(static_cast<std::size_t>(stored));
  if (stored > 0) {
    const herr_t read = H5Dread(id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, all.data());
    const std::string reason = read < 0 ? hdf5_reason() : std::string();
    H5Dclose(id);
    if (read < 0) throw RestartError("/time cannot be read: " + reason);
  } else {
    H5Dclose(id);
  }
  times_.assign(all.begin(), all.begin() + frames_);
}

ResultFile::~ResultFile() {
  try {
    if (file_ >= 0 && renamed_) flush_frames();  // an unfinished run keeps its last frames too
  } catch (const std::exception&) {
    // the file is being abandoned on an error already: keep what the last flush wrote
  }
  close_all();
  if (!renamed_) std::remove(partial_.c_str());  // abandoned before its first frame
}

void ResultFile::close_all() {
  for (auto& [name, s] : series_)
    if (s.id >= 0) {
      H5Dclose(s.id);
      s.id = -1;
    }
  if (file_ >= 0) {
    H5Fclose(file_);
    file_ = -1;
  }
}

void ResultFile::set_attribute(const std::string& name, const std::string& value) {
  if (discard_) return;
  write_string_attribute(file_, name, value);
}

void ResultFile::write_static(const std::string& dataset, const std::vector<hsize_t>& dims,
                              const double* data) {
  write_static_typed(dataset, dims, H5T_NATIVE_DOUBLE, data);
}

void ResultFile::write_static(const std::string& dataset, const std::vector<hsize_t>& dims,
                              const long long* data) {
  write_static_typed(dataset, dims, H5T_NATIVE_LLONG, data);
}

void ResultFile::write_static_typed(const std::string& dataset, const std::vector<hsize_t>& dims,
                                    hid_t type, const void* data) {
  if (discard_) return;
  if (restart_ && H5Lexists(file_, dataset.c_str(), H5P_DEFAULT) > 0) return;  // kept from the run
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t lcpl = intermediate_groups();
  const hid_t id = check_id(H5Dcreate2(file_, dataset.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT),
                            "creating " + dataset);
  check(H5Dwrite(id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + dataset);
  H5Dclose(id);
  H5Pclose(lcpl);
  H5Sclose(space);
}

void ResultFile::reopen_series(const std::string& dataset, Series s) {
  if (H5Lexists(file_, dataset.c_str(), H5P_DEFAULT) <= 0)
    throw RestartError("--restart " + path_ + ": the file has no series /" + dataset +
                       " (written for another case?)");
  s.id = check_id(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT), "opening " + dataset);
  std::vector<hsize_t> dims{static_cast<hsize_t>(frames_)};
  dims.insert(dims.end(), s.frame_dims.begin(), s.frame_dims.end());
  const hid_t space = H5Dget_space(s.id);
  std::vector<hsize_t> found(static_cast<std::size_t>(std::max(H5Sget_simple_extent_ndims(space), 0)));
  H5Sget_simple_extent_dims(space, found.data(), nullptr);
  H5Sclose(space);
  if (found.size() != dims.size() || !std::equal(found.begin() + 1, found.end(), dims.begin() + 1) ||
      found[0] < dims[0]) {
    H5Dclose(s.id);
    throw RestartError("--restart " + path_ + ": the series /" + dataset +
                       " does not have the layout of this case");
  }
  check(H5Dset_extent(s.id, dims.data()), "cutting back " + dataset);
  s.written = dataset == "time" ? static_cast<long>(times_.size()) : frames_;
  Series& slot = series_[dataset];
  if (slot.id >= 0) H5Dclose(slot.id);
  slot = s;
}

void ResultFile::add_series(const std::string& dataset, const std::vector<hsize_t>& frame_dims) {
  if (discard_) return;
  if (appending_) throw std::logic_error("ResultFile::add_series after begin_frames");
  Series s;
  s.frame_dims = frame_dims;
  s.frame_size = std::accumulate(frame_dims.begin(), frame_dims.end(), hsize_t{1}, std::multiplies<>());
  if (restart_) {  // the series of the run continued, cut back to the checkpoint's frames
    try {
      reopen_series(dataset, s);
    } catch (const OutputError& e) {  // a damaged file: bad input
      throw RestartError("--restart " + path_ + ": cannot read it: " + e.what());
    }
    return;
  }
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{1};
  for (hsize_t d : frame_dims) {
    dims.push_back(d);
    max.push_back(d);
    chunk.push_back(std::max<hsize_t>(d, 1));
  }
  // Scalars per frame: chunks of 1024 frames; arrays: one frame per chunk.
  if (frame_dims.empty()) chunk[0] = 1024;
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data());
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
  const hid_t lcpl = intermediate_groups();
  s.id = check_id(H5Dcreate2(file_, dataset.c_str(), H5T_NATIVE_DOUBLE, space, lcpl, dcpl, H5P_DEFAULT),
                  "creating " + dataset);
  H5Pclose(lcpl);
  H5Pclose(dcpl);
  H5Sclose(space);
  Series& slot = series_[dataset];
  if (slot.id >= 0) H5Dclose(slot.id);
  slot = s;
}

void ResultFile::begin_frames() {
  if (discard_) return;
  // Placeholders, so that a killed run's file carries the summary attributes too.
  write_number_attribute(file_, "wall_time", H5T_NATIVE_DOUBLE, 0.0);
  write_number_attribute(file_, "steps", H5T_NATIVE_LONG, 0L);
  write_string_attribute(file_, "status", "running");
  check(H5Fflush(file_, H5F_SCOPE_LOCAL), "flushing the layout");
  if (restart_) {  // continued in place: nothing to rename
    appending_ = true;
    write_xdmf_sidecar();
    return;
  }
  std::error_code ec;
  replaced_ = std::filesystem::exists(path_, ec);
  std::filesystem::rename(partial_, path_, ec);
  if (ec) throw OutputError("cannot rename " + partial_ + " to " + path_ + ": " + ec.message());
  renamed_ = true;
  appending_ = true;
  write_xdmf_sidecar();
}

void ResultFile::append(const std::string& dataset, const double* data) {
  if (discard_) return;
  auto it = series_.find(dataset);
  if (it == series_.end()) throw std::logic_error("ResultFile::append: unknown series " + dataset);
  Series& s = it->second;
  errno = 0;
  std::vector<hsize_t> dims{static_cast<hsize_t>(s.written + 1)}, start{static_cast<hsize_t>(s.written)},
      count{1};
  for (hsize_t d : s.frame_dims) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  check(H5Dset_extent(s.id, dims.data()), "extending " + dataset);
  const hid_t file_space = H5Dget_space(s.id);
  H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  const hid_t mem_space = H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr);
  check(H5Dwrite(s.id, H5T_NATIVE_DOUBLE, mem_space, file_space, H5P_DEFAULT, data),
        "writing a frame of " + dataset);
  H5Sclose(mem_space);
  H5Sclose(file_space);
  ++s.written;
}

void ResultFile::add_frame_views(long frame) {
  for (const XdmfGrid& g : layout_) {
    if (g.points == 0) continue;
    std::vector<std::string> names{"position"};
    names.insert(names.end(), g.vectors.begin(), g.vectors.end());
    for (const std::string& name : names) {
      const std::string view = frame_view_path(g.name, name, static_cast<std::size_t>(frame));
      if (restart_ && H5Lexists(file_, view.c_str(), H5P_DEFAULT) > 0) continue;  // a frame rewritten
      const std::string source = "/" + g.name + "/" + name;
      const hsize_t n = g.points;
      const hsize_t view_dims[2] = {n, 3}, source_dims[3] = {static_cast<hsize_t>(frame) + 1, n, 3},
                    source_max[3] = {H5S_UNLIMITED, n, 3}, start[3] = {static_cast<hsize_t>(frame), 0, 0},
                    count[3] = {1, n, 3};
      const hid_t view_space = H5Screate_simple(2, view_dims, nullptr);
      const hid_t source_space = H5Screate_simple(3, source_dims, source_max);
      H5Sselect_hyperslab(source_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      check(H5Pset_virtual(dcpl, view_space, ".", source.c_str(), source_space), "mapping " + view);
      const hid_t lcpl = intermediate_groups();
      const hid_t id = check_id(H5Dcreate2(file_, view.c_str(), H5T_NATIVE_DOUBLE, view_space, lcpl, dcpl,
                                           H5P_DEFAULT), "creating " + view);
      H5Dclose(id);
      H5Pclose(lcpl);
      H5Pclose(dcpl);
      H5Sclose(source_space);
      H5Sclose(view_space);
    }
  }
}

void ResultFile::end_frame(double time) {
  if (discard_) {
    ++frames_;
    return;
  }
  for (auto& [name, s] : series_)
    if (name != "time" && s.written != frames_ + 1)
      throw std::logic_error("ResultFile::end_frame: series " + name + " not filled this frame");
  add_frame_views(frames_);
  pending_times_.push_back(time);
  ++frames_;
  // A flush costs a metadata write of every series: at most once a second (and for the first
  // frame), so a killed run loses at most the last second of frames.
  const auto now = std::chrono::steady_clock::now();
  if (frames_ == 1 || now - last_flush_ >= std::chrono::seconds(1)) flush_frames();
}

void ResultFile::flush_frames(bool sidecar) {
  if (pending_times_.empty()) return;
  errno = 0;
  // Two flushes: the frames' data first, then /time, whose length is the number of complete
  // frames. A kill during the first flush leaves /time short, never too long.
  check(H5Fflush(file_, H5F_SCOPE_LOCAL), "flushing the frames");
  for (double t : pending_times_) append("time", &t);
  check(H5Fflush(file_, H5F_SCOPE_LOCAL), "flushing the frame times");
  times_.insert(times_.end(), pending_times_.begin(), pending_times_.end());
  pending_times_.clear();
  last_flush_ = std::chrono::steady_clock::now();
  if (sidecar) write_xdmf_sidecar();  // lists the flushed frames only
}

void ResultFile::write_xdmf_sidecar() {
  const std::filesystem::path h5(path_);
  std::filesystem::path xmf = h5;
  xmf.replace_extension(".xmf");
  const std::filesystem::path tmp = xmf.string() + ".tmp";
  {
    errno = 0;
    std::ofstream out(tmp);
    out << xdmf_text(layout_, h5.filename().string(), times_);
    out.flush();
    if (!out)
      throw OutputError("cannot write " + tmp.string() + (errno ? std::string(": ") + std::strerror(errno) : std::string()));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, xmf, ec);  // atomic: a reader never sees half a sidecar
  if (ec) throw OutputError("cannot rename " + tmp.string() + " to " + xmf.string() + ": " + ec.message());
}

void ResultFile::note_restart(const std::string& line) {
  if (discard_) return;
  const std::string before = read_string_attribute(file_, "restarts");
  write_string_attribute(file_, "restarts", before.empty() ? line : before + "\n" + line);
}

void ResultFile::write_checkpoint(psy::StateArchive state, double time, long steps) {
  if (discard_) return;
  // The frames it belongs with are on disk first; the sidecar (1.1 MB for 6.1's 400 frames,
  // most of a checkpoint's cost) follows at the next flush, within a second.
  flush_frames(false);
  Checkpoint c;
  c.slot.assign(1, checkpoint_slot_ == "a" ? 'b' : 'a');  // the newest one stays valid meanwhile
  c.time = time;
  c.steps = steps;
  c.frames = frames_;
  c.state = std::move(state);
  io::write_checkpoint(file_, c);
  checkpoint_slot_ = c.slot;
}

void ResultFile::finish(double wall_time, long steps, const std::string& status) {
  if (file_ < 0) return;
  flush_frames();
  write_number_attribute(file_, "wall_time", H5T_NATIVE_DOUBLE, wall_time);
  write_number_attribute(file_, "steps", H5T_NATIVE_LONG, steps);
  write_string_attribute(file_, "status", status);
  write_xdmf_sidecar();
  close_all();
}

}  // namespace io
