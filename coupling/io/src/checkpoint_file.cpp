#include "io/checkpoint_file.hpp"

#include "hdf5_util.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace io {

using namespace detail;

namespace {

// Chunks of at most 64 Ki values (512 KiB), each with its Fletcher-32 checksum, which HDF5
// verifies on every read (a failing chunk fails H5Dread). Empty entries have no chunk.
template <class T>
void write_entry(hid_t group, const std::string& name, hid_t type, const std::vector<T>& values) {
  const hsize_t n = values.size();
  const hsize_t chunk = std::min<hsize_t>(std::max<hsize_t>(n, 1), hsize_t{1} << 16);
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t lcpl = intermediate_groups();
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (n > 0) {
    H5Pset_chunk(dcpl, 1, &chunk);
    H5Pset_fletcher32(dcpl);
  }
  const hid_t id = check_id(H5Dcreate2(group, name.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT),
                            "creating checkpoint entry " + name);
  if (n > 0) check(H5Dwrite(id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "writing checkpoint entry " + name);
  H5Dclose(id);
  H5Pclose(dcpl);
  H5Pclose(lcpl);
  H5Sclose(space);
}

// FNV-1a, 64 bit (Fowler, Noll, Vo), over 8-byte words in four interleaved lanes: word k of
// the stream goes to lane k % 4 as h = (h xor word) * 1099511628211, each lane from
// 14695981039346656037 + its number, and the lanes end in one FNV-1a chain. Each step is a
// bijection of its lane, so any one changed byte changes the digest; four independent chains
// of one multiplication per 8 bytes run about 30x the byte-wise form's speed.
class Digest {
 public:
  void add(const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (; bytes > 0 && fill_ > 0; --bytes) push_byte(*p++);  // finish a partial word first
    for (; bytes >= 32; bytes -= 32, p += 32) {
      std::uint64_t w[4];
      std::memcpy(w, p, sizeof w);
      for (int k = 0; k < 4; ++k) lane_[(next_ + k) & 3] = (lane_[(next_ + k) & 3] ^ w[k]) * kPrime;
    }
    for (; bytes > 0; --bytes) push_byte(*p++);
  }
  template <class T>
  void add_value(const T& v) { add(&v, sizeof v); }
  void add_text(const std::string& s) {
    add_value(s.size());
    add(s.data(), s.size());
  }
  std::uint64_t value() const {
    Digest d = *this;
    while (d.fill_ > 0) d.push_byte(0);  // the partial word, zero-padded
    std::uint64_t h = 14695981039346656037ull;
    for (std::uint64_t lane : d.lane_) h = (h ^ lane) * kPrime;
    return h;
  }

 private:
  static constexpr std::uint64_t kPrime = 1099511628211ull;
  void push_byte(unsigned char b) {
    word_ |= std::uint64_t{b} << (8 * fill_);
    if (++fill_ == 8) {
      lane_[next_] = (lane_[next_] ^ word_) * kPrime;
      next_ = (next_ + 1) & 3, word_ = 0, fill_ = 0;
    }
  }
  std::uint64_t lane_[4] = {14695981039346656037ull, 14695981039346656038ull, 14695981039346656039ull,
                            14695981039346656040ull};
  std::uint64_t word_ = 0;  // the bytes of a word not yet complete, little end first
  int fill_ = 0;            // bytes in word_
  int next_ = 0;            // lane of the next word
};

// The digest of a whole checkpoint: every entry's name, length and values, and its attributes.
std::uint64_t checkpoint_digest(const Checkpoint& c) {
  Digest d;
  for (const auto& [name, v] : c.state.reals) {
    d.add_text(name);
    d.add_value(v.size());
    d.add(v.data(), v.size() * sizeof(double));
  }
  for (const auto& [name, v] : c.state.integers) {
    d.add_text(name);
    d.add_value(v.size());
    d.add(v.data(), v.size() * sizeof(std::int64_t));
  }
  d.add_value(c.time);
  d.add_value(static_cast<std::int64_t>(c.steps));
  d.add_value(static_cast<std::int64_t>(c.frames));
  return d.value();
}

constexpr const char* kDigestAttribute = "fnv1a64_lanes";

// What H5Lvisit fills: the entries, and HDF5's reason when one cannot be read.
struct ReadEntries {
  psy::StateArchive& state;
  std::string reason;
};

herr_t read_entry(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto& out = *static_cast<ReadEntries*>(data);
  psy::StateArchive& state = out.state;
  const hid_t obj = H5Oopen(group, name, H5P_DEFAULT);
  if (obj < 0) {
    out.reason = std::string(name) + ": " + hdf5_reason();
    return -1;
  }
  herr_t status = 0;
  if (H5Iget_type(obj) == H5I_DATASET) {
    const hid_t space = H5Dget_space(obj);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    const hid_t type = H5Dget_type(obj);
    const bool integer = H5Tget_class(type) == H5T_INTEGER;
    if (integer) {
      std::vector<std::int64_t>& v = state.integers[name];
      v.resize(static_cast<std::size_t>(n));
      if (n > 0) status = H5Dread(obj, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    } else {
      std::vector<double>& v = state.reals[name];
      v.resize(static_cast<std::size_t>(n));
      if (n > 0) status = H5Dread(obj, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    }
    if (status < 0) out.reason = std::string(name) + ": " + hdf5_reason();
    H5Tclose(type);
    H5Sclose(space);
  }
  H5Oclose(obj);
  return status < 0 ? -1 : 0;
}

}  // namespace

std::optional<Checkpoint> read_checkpoint(hid_t file) {
  if (H5Lexists(file, "checkpoint", H5P_DEFAULT) <= 0) return std::nullopt;
  const hid_t root = check_id(H5Gopen2(file, "checkpoint", H5P_DEFAULT), "opening /checkpoint");
  Checkpoint c;
  c.slot = read_string_attribute(root, "current");
  if (c.slot.empty() || H5Lexists(root, c.slot.c_str(), H5P_DEFAULT) <= 0) {
    H5Gclose(root);
    return std::nullopt;
  }
  const std::string where = "its checkpoint /checkpoint/" + c.slot;
  const hid_t g = H5Gopen2(root, c.slot.c_str(), H5P_DEFAULT);
  const std::string unopened = g < 0 ? hdf5_reason() : std::string();
  H5Gclose(root);
  if (g < 0) throw RestartError(where + " cannot be opened: " + unopened);
  if (H5Aexists(g, kDigestAttribute) <= 0) {
    H5Gclose(g);
    throw RestartError(where + " carries no checksum (written by a version before checksummed "
                       "checkpoints, or damaged): run the case from the start");
  }
  std::uint64_t stored = 0;
  herr_t status = -1;
  ReadEntries entries{c.state, {}};
  try {
    c.time = read_number_attribute<double>(g, "time", H5T_NATIVE_DOUBLE);
    c.steps = read_number_attribute<long>(g, "steps", H5T_NATIVE_LONG);
    c.frames = read_number_attribute<long>(g, "frames", H5T_NATIVE_LONG);
    stored = read_number_attribute<std::uint64_t>(g, kDigestAttribute, H5T_NATIVE_UINT64);
    status = H5Lvisit(g, H5_INDEX_NAME, H5_ITER_INC, read_entry, &entries);
    if (status < 0 && entries.reason.empty()) entries.reason = hdf5_reason();
  } catch (const OutputError& e) {  // an attribute that cannot be read
    entries.reason = e.what();
  }
  H5Gclose(g);
  if (status < 0) throw RestartError(where + " is damaged: " + entries.reason);
  if (checkpoint_digest(c) != stored)
    throw RestartError(where + " is damaged: its FNV-1a checksum does not match its contents");
  return c;
}

void drop_older_checkpoint(hid_t file, const std::string& current) {
  const std::string older = current == "a" ? "b" : "a";
  const hid_t root = check_id(H5Gopen2(file, "checkpoint", H5P_DEFAULT), "opening /checkpoint");
  const bool exists = H5Lexists(root, older.c_str(), H5P_DEFAULT) > 0;
  const herr_t dropped = exists ? H5Ldelete(root, older.c_str(), H5P_DEFAULT) : 0;
  const std::string reason = dropped < 0 ? hdf5_reason() : std::string();
  H5Gclose(root);
  if (dropped < 0) throw RestartError("its older checkpoint /checkpoint/" + older + " is damaged: " + reason);
}

void write_checkpoint(hid_t file, const Checkpoint& c) {
  errno = 0;
  if (H5Lexists(file, "checkpoint", H5P_DEFAULT) <= 0)
    H5Gclose(check_id(H5Gcreate2(file, "checkpoint", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "creating /checkpoint"));
  const hid_t root = check_id(H5Gopen2(file, "checkpoint", H5P_DEFAULT), "opening /checkpoint");
  if (H5Lexists(root, c.slot.c_str(), H5P_DEFAULT) > 0)
    check(H5Ldelete(root, c.slot.c_str(), H5P_DEFAULT), "deleting the older checkpoint");
  const hid_t g = check_id(H5Gcreate2(root, c.slot.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                           "creating /checkpoint/" + c.slot);
  for (const auto& [name, v] : c.state.reals) write_entry(g, name, H5T_NATIVE_DOUBLE, v);
  for (const auto& [name, v] : c.state.integers) write_entry(g, name, H5T_NATIVE_INT64, v);
  write_number_attribute(g, "time", H5T_NATIVE_DOUBLE, c.time);
  write_number_attribute(g, "steps", H5T_NATIVE_LONG, c.steps);
  write_number_attribute(g, "frames", H5T_NATIVE_LONG, c.frames);
  write_number_attribute(g, kDigestAttribute, H5T_NATIVE_UINT64, checkpoint_digest(c));
  H5Gclose(g);
  check(H5Fflush(file, H5F_SCOPE_LOCAL), "flushing the checkpoint");
  write_string_attribute(root, "current", c.slot);  // only now: the new slot is complete on disk
  H5Gclose(root);
  check(H5Fflush(file, H5F_SCOPE_LOCAL), "flushing the checkpoint");
}

StoredCase read_stored_case(const std::string& path) {
  start_hdf5();
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_file_locking(fapl, false, true);
  errno = 0;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  const std::string unopened = file < 0 ? open_reason(path) : std::string();
  H5Pclose(fapl);
  if (file < 0) throw RestartError("--restart " + path + ": cannot open it as a result file: " + unopened);
  StoredCase c;
  try {
    c.json = read_string_attribute(file, "case");
    c.case_file = read_string_attribute(file, "case_file");
    c.code_version = read_string_attribute(file, "code_version");
  } catch (const OutputError& e) {
    H5Fclose(file);
    throw RestartError("--restart " + path + ": cannot read it: " + e.what());
  }
  H5Fclose(file);
  if (c.json.empty()) throw RestartError("--restart " + path + ": the file records no case (root attribute \"case\")");
  return c;
}

}  // namespace io
