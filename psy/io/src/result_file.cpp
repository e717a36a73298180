#include "psy/io/result_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>

namespace psy::io {

namespace {

// The operating system's reason, when the failed HDF5 call set one (callers clear errno first).
std::string os_reason() {
  return errno ? std::string(": ") + std::strerror(errno) : std::string();
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw OutputError("HDF5: " + what + " failed" + os_reason());
}

hid_t check_id(hid_t id, const std::string& what) {
  if (id < 0) throw OutputError("HDF5: " + what + " failed" + os_reason());
  return id;
}

// Link creation property list that creates missing intermediate groups.
hid_t intermediate_groups() {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
  if (H5Aexists(object, name.c_str()) > 0) H5Adelete(object, name.c_str());
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::max<std::size_t>(value.size(), 1));
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = check_id(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                              "creating attribute " + name);
  check(H5Awrite(attr, type, value.empty() ? " " : value.c_str()), "writing attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

template <class T>
void write_number_attribute(hid_t object, const std::string& name, hid_t type, T value) {
  if (H5Aexists(object, name.c_str()) > 0) H5Adelete(object, name.c_str());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = check_id(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                              "creating attribute " + name);
  check(H5Awrite(attr, type, &value), "writing attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
}

}  // namespace

ResultFile::ResultFile(const std::string& path)
    : path_(path), lock_(path), partial_(path + ".partial") {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported as OutputError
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
  // with dense attribute storage on the root group lifts the limit.
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18);
  // No file lock: ParaView, h5py and the scripts may read a running result (every flush leaves a
  // consistent file; a reader sees the frames up to the last one, /time telling how many).
  H5Pset_file_locking(fapl, false, true);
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
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t lcpl = intermediate_groups();
  const hid_t id = check_id(H5Dcreate2(file_, dataset.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT),
                            "creating " + dataset);
  check(H5Dwrite(id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + dataset);
  H5Dclose(id);
  H5Pclose(lcpl);
  H5Sclose(space);
}

void ResultFile::add_series(const std::string& dataset, const std::vector<hsize_t>& frame_dims) {
  if (appending_) throw std::logic_error("ResultFile::add_series after begin_frames");
  Series s;
  s.frame_dims = frame_dims;
  s.frame_size = std::accumulate(frame_dims.begin(), frame_dims.end(), hsize_t{1}, std::multiplies<>());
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
  // Placeholders, so that a killed run's file carries the summary attributes too.
  write_number_attribute(file_, "wall_time", H5T_NATIVE_DOUBLE, 0.0);
  write_number_attribute(file_, "steps", H5T_NATIVE_LONG, 0L);
  write_string_attribute(file_, "status", "running");
  check(H5Fflush(file_, H5F_SCOPE_LOCAL), "flushing the layout");
  std::error_code ec;
  replaced_ = std::filesystem::exists(path_, ec);
  std::filesystem::rename(partial_, path_, ec);
  if (ec) throw OutputError("cannot rename " + partial_ + " to " + path_ + ": " + ec.message());
  renamed_ = true;
  appending_ = true;
  write_xdmf_sidecar();
}

void ResultFile::append(const std::string& dataset, const double* data) {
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

void ResultFile::end_frame(double time) {
  for (auto& [name, s] : series_)
    if (name != "time" && s.written != frames_ + 1)
      throw std::logic_error("ResultFile::end_frame: series " + name + " not filled this frame");
  pending_times_.push_back(time);
  ++frames_;
  // A flush costs a metadata write of every series: at most once a second (and for the first
  // frame), so a killed run loses at most the last second of frames.
  const auto now = std::chrono::steady_clock::now();
  if (frames_ == 1 || now - last_flush_ >= std::chrono::seconds(1)) flush_frames();
}

void ResultFile::flush_frames() {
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
  write_xdmf_sidecar();  // lists the flushed frames only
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

void ResultFile::finish(double wall_time, long steps, const std::string& status) {
  if (file_ < 0) return;
  flush_frames();
  write_number_attribute(file_, "wall_time", H5T_NATIVE_DOUBLE, wall_time);
  write_number_attribute(file_, "steps", H5T_NATIVE_LONG, steps);
  write_string_attribute(file_, "status", status);
  write_xdmf_sidecar();
  close_all();
}

}  // namespace psy::io
