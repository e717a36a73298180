#pragma once
// Small HDF5 functions of the result file (result_file.cpp, checkpoint_file.cpp); errors become
// OutputError with the operating system's reason, or HDF5's where the system gives none.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>

#include <unistd.h>

#include <hdf5.h>

#include "io/errors.hpp"

namespace io::detail {

// Before the first HDF5 call of the process: errors are reported as exceptions, not printed; and
// no exit handler of the library, which would close what a failure in a damaged file left open
// by walking its damaged metadata again (and crash). The files themselves are closed by
// ResultFile.
inline void start_hdf5() {
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

// The operating system's reason, when the failed HDF5 call set one (callers clear errno first).
inline std::string os_reason() {
  return errno ? std::string(": ") + std::strerror(errno) : std::string();
}

// HDF5's own reason for the call that just failed, in one line: the description of the most
// specific entry of its error stack (where the fault was detected), e.g. "truncated file: eof =
// 4096, sblock->base_addr = 0, stored_eof = 81921". Read it before any further HDF5 call,
// which clears the stack.
inline std::string hdf5_reason() {
  std::string reason;
  const auto first = [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
    auto& r = *static_cast<std::string*>(out);
    if (r.empty() && e->desc && *e->desc) r = e->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, first, &reason);
  std::replace(reason.begin(), reason.end(), '\n', ' ');
  return reason.empty() ? "HDF5 gives no reason" : reason;
}

// Why H5Fopen just failed on `path`: the operating system's reason where the file cannot be
// read at all (missing, no permission), else HDF5's (truncated, not HDF5, damaged).
inline std::string open_reason(const std::string& path) {
  if (access(path.c_str(), R_OK) != 0) return std::strerror(errno);
  return hdf5_reason();
}

// The operating system's reason where the call set one, else HDF5's.
inline std::string failure_reason() {
  return errno ? os_reason() : ": " + hdf5_reason();
}

inline void check(herr_t status, const std::string& what) {
  if (status < 0) throw OutputError("HDF5: " + what + " failed" + failure_reason());
}

inline hid_t check_id(hid_t id, const std::string& what) {
  if (id < 0) throw OutputError("HDF5: " + what + " failed" + failure_reason());
  return id;
}

// Link creation property list that creates missing intermediate groups.
inline hid_t intermediate_groups() {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

inline void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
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
inline void write_number_attribute(hid_t object, const std::string& name, hid_t type, T value) {
  if (H5Aexists(object, name.c_str()) > 0) H5Adelete(object, name.c_str());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = check_id(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                              "creating attribute " + name);
  check(H5Awrite(attr, type, &value), "writing attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
}


// A string attribute's value; empty when the object has no such attribute.
inline std::string read_string_attribute(hid_t object, const std::string& name) {
  if (H5Aexists(object, name.c_str()) <= 0) return {};
  const hid_t attr = check_id(H5Aopen(object, name.c_str(), H5P_DEFAULT), "opening attribute " + name);
  const hid_t type = H5Aget_type(attr);
  std::string value;
  if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) > 0) {  // as h5py writes them
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(type));
    char* text = nullptr;
    check(H5Aread(attr, mem, &text), "reading attribute " + name);
    if (text) value = text;
    H5free_memory(text);
    H5Tclose(mem);
  } else if (H5Tget_class(type) == H5T_STRING) {
    value.resize(H5Tget_size(type));
    check(H5Aread(attr, type, value.data()), "reading attribute " + name);
    value.resize(std::strlen(value.c_str()));  // fixed-size strings may be padded with NULs
  }
  H5Tclose(type);
  H5Aclose(attr);
  return value;
}

template <class T>
inline T read_number_attribute(hid_t object, const std::string& name, hid_t type) {
  T value{};
  const hid_t attr = check_id(H5Aopen(object, name.c_str(), H5P_DEFAULT), "opening attribute " + name);
  check(H5Aread(attr, type, &value), "reading attribute " + name);
  H5Aclose(attr);
  return value;
}

}  // namespace io::detail
