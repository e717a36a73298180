#include "psy/io/checkpoint_file.hpp"

#include "hdf5_util.hpp"

namespace psy::io {

using namespace detail;

namespace {

template <class T>
void write_entry(hid_t group, const std::string& name, hid_t type, const std::vector<T>& values) {
  const hsize_t n = values.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t lcpl = intermediate_groups();
  const hid_t id = check_id(H5Dcreate2(group, name.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT),
                            "creating checkpoint entry " + name);
  if (n > 0) check(H5Dwrite(id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "writing checkpoint entry " + name);
  H5Dclose(id);
  H5Pclose(lcpl);
  H5Sclose(space);
}

herr_t read_entry(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto& state = *static_cast<psy::StateArchive*>(data);
  const hid_t obj = H5Oopen(group, name, H5P_DEFAULT);
  if (obj < 0) return -1;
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
  const hid_t g = check_id(H5Gopen2(root, c.slot.c_str(), H5P_DEFAULT), "opening /checkpoint/" + c.slot);
  c.time = read_number_attribute<double>(g, "time", H5T_NATIVE_DOUBLE);
  c.steps = read_number_attribute<long>(g, "steps", H5T_NATIVE_LONG);
  c.frames = read_number_attribute<long>(g, "frames", H5T_NATIVE_LONG);
  const herr_t visited = H5Lvisit(g, H5_INDEX_NAME, H5_ITER_INC, read_entry, &c.state);
  H5Gclose(g);
  H5Gclose(root);
  check(visited, "reading the checkpoint /checkpoint/" + c.slot);
  return c;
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
  H5Gclose(g);
  check(H5Fflush(file, H5F_SCOPE_LOCAL), "flushing the checkpoint");
  write_string_attribute(root, "current", c.slot);  // only now: the new slot is complete on disk
  H5Gclose(root);
  check(H5Fflush(file, H5F_SCOPE_LOCAL), "flushing the checkpoint");
}

StoredCase read_stored_case(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_file_locking(fapl, false, true);
  errno = 0;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  const int err = errno;
  H5Pclose(fapl);
  if (file < 0)
    throw RestartError("--restart " + path + ": cannot open it as a result file" +
                       (err ? std::string(": ") + std::strerror(err) : std::string()));
  StoredCase c;
  c.json = read_string_attribute(file, "case");
  c.case_file = read_string_attribute(file, "case_file");
  H5Fclose(file);
  if (c.json.empty()) throw RestartError("--restart " + path + ": the file records no case (root attribute \"case\")");
  return c;
}

}  // namespace psy::io
