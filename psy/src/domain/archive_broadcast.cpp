#include "psy/domain/archive_broadcast.hpp"

#include <cstring>

namespace psy::domain {

namespace {

// names as bytes, then per entry its length and its values (int64 stored bit for bit)
void pack(const psy::StateArchive& a, std::vector<char>& names, std::vector<double>& values) {
  auto add = [&](const std::string& name, char kind, std::size_t n) {
    names.push_back(kind);
    names.insert(names.end(), name.begin(), name.end());
    names.push_back('\0');
    values.push_back(static_cast<double>(n));
  };
  for (const auto& [name, v] : a.reals) {
    add(name, 'r', v.size());
    values.insert(values.end(), v.begin(), v.end());
  }
  for (const auto& [name, v] : a.integers) {
    add(name, 'i', v.size());
    for (std::int64_t x : v) {
      double d;
      std::memcpy(&d, &x, sizeof d);
      values.push_back(d);
    }
  }
}

}  // namespace

void broadcast_archive(psy::StateArchive& a, int root, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::vector<char> names;
  std::vector<double> values;
  if (rank == root) pack(a, names, values);
  long long sizes[2] = {static_cast<long long>(names.size()), static_cast<long long>(values.size())};
  MPI_Bcast(sizes, 2, MPI_LONG_LONG, root, comm);
  names.resize(static_cast<std::size_t>(sizes[0]));
  values.resize(static_cast<std::size_t>(sizes[1]));
  MPI_Bcast(names.data(), static_cast<int>(names.size()), MPI_CHAR, root, comm);
  MPI_Bcast(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, root, comm);
  if (rank == root) return;
  a = psy::StateArchive{};
  std::size_t at = 0, v = 0;
  while (at < names.size()) {
    const char kind = names[at++];
    const std::string name(names.data() + at);
    at += name.size() + 1;
    const std::size_t n = static_cast<std::size_t>(values[v++]);
    if (kind == 'r') {
      a.reals[name].assign(values.begin() + static_cast<long>(v), values.begin() + static_cast<long>(v + n));
    } else {
      std::vector<std::int64_t>& out = a.integers[name];
      out.resize(n);
      for (std::size_t k = 0; k < n; ++k) std::memcpy(&out[k], &values[v + k], sizeof(double));
    }
    v += n;
  }
}

}  // namespace psy::domain
