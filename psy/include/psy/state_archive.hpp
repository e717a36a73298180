#pragma once
// A restart checkpoint as named arrays of plain numbers: what a solver needs to continue
// bit-identically (cases/README.md, "Restart"). Reals are doubles copied bit for bit; counters, indices
// and flags are 64-bit integers. Names may hold '/': the result file keeps every entry as a
// dataset /checkpoint/<slot>/<name> (io/checkpoint_file.hpp).
//
// psy::World and coupling::CoupledSimulation write their state into one (giraffe::Model into
// its own plain giraffe::StateArrays, which the coupling files under a prefix: psy and giraffe
// never include each other) and read it back into an object built from the same case. A missing entry or one of
// the wrong size is std::invalid_argument (exit status 2: the checkpoint is not of this case).
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace psy {

// The largest counter a checkpoint may hold (steps, builds, solves): 2^53. No run reaches it (at
// most 2^40 steps, README "Limits"), it converts to a double exactly, and the sums of two such
// counters stay far inside an int64.
inline constexpr std::int64_t kMaxRestoredCount = std::int64_t{1} << 53;

class StateArchive {
 public:
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> integers;

  void put(const std::string& name, double v) { reals[name] = {v}; }
  void put_integer(const std::string& name, std::int64_t v) { integers[name] = {v}; }
  // Eigen fixed-size objects (vectors, matrices) or doubles, one after the other.
  template <class T>
  void put_all(const std::string& name, const std::vector<T>& v) {
    std::vector<double>& out = reals[name];
    out.clear();
    out.reserve(v.size() * kWidth<T>);
    for (const T& x : v) append(out, x);
  }
  template <class Int>
  void put_integers(const std::string& name, const std::vector<Int>& v) {
    integers[name].assign(v.begin(), v.end());
  }

  double real(const std::string& name) const { return find(reals, name, 1)[0]; }
  std::int64_t integer(const std::string& name) const { return find(integers, name, 1)[0]; }
  // `count` objects (any number when count < 0) into `out`, resized.
  template <class T>
  void get_all(const std::string& name, std::vector<T>& out, long count = -1) const {
    const std::vector<double>& in = find(reals, name, count < 0 ? -1 : count * long{kWidth<T>});
    if (in.size() % kWidth<T> != 0) throw mismatch(name, in.size(), "a multiple of " + std::to_string(kWidth<T>));
    out.resize(in.size() / kWidth<T>);
    const double* p = in.data();
    for (T& x : out) p = extract(p, x);
  }
  template <class Int>
  void get_integers(const std::string& name, std::vector<Int>& out, long count = -1) const {
    const std::vector<std::int64_t>& in = find(integers, name, count);
    out.assign(in.begin(), in.end());
  }

  // The same, every value checked to lie in [lo, hi]: restored indices, flags and counters are
  // validated against the model built from the case, so that a damaged checkpoint or one of
  // another version is refused instead of read as an index (std::invalid_argument).
  std::int64_t integer_in(const std::string& name, std::int64_t lo, std::int64_t hi) const {
    return find_in(name, 1, lo, hi)[0];
  }
  template <class Int>
  void get_integers_in(const std::string& name, std::vector<Int>& out, long count, std::int64_t lo,
                       std::int64_t hi) const {
    const std::vector<std::int64_t>& in = find_in(name, count, lo, hi);
    out.assign(in.begin(), in.end());
  }

  // Every entry of `part` under `prefix` (coupling gathers its solvers' archives).
  void merge(const StateArchive& part, const std::string& prefix) {
    for (const auto& [k, v] : part.reals) reals[prefix + k] = v;
    for (const auto& [k, v] : part.integers) integers[prefix + k] = v;
  }
  // The entries under `prefix`, without it.
  StateArchive under(const std::string& prefix) const {
    StateArchive a;
    for (const auto& [k, v] : reals)
      if (k.starts_with(prefix)) a.reals[k.substr(prefix.size())] = v;
    for (const auto& [k, v] : integers)
      if (k.starts_with(prefix)) a.integers[k.substr(prefix.size())] = v;
    return a;
  }

 private:
  template <class T>
  static constexpr long width() {
    if constexpr (std::is_arithmetic_v<T>) return 1;
    else return T::SizeAtCompileTime;
  }
  template <class T>
  static constexpr long kWidth = width<T>();

  template <class T>
  static void append(std::vector<double>& out, const T& x) {
    if constexpr (std::is_arithmetic_v<T>) out.push_back(static_cast<double>(x));
    else out.insert(out.end(), x.data(), x.data() + kWidth<T>);
  }
  template <class T>
  static const double* extract(const double* p, T& x) {
    if constexpr (std::is_arithmetic_v<T>) x = static_cast<T>(*p);
    else for (long k = 0; k < kWidth<T>; ++k) x.data()[k] = p[k];
    return p + kWidth<T>;
  }
  static std::invalid_argument mismatch(const std::string& name, std::size_t found, const std::string& expected) {
    return std::invalid_argument("the checkpoint's " + name + " holds " + std::to_string(found) +
                                 " values where this case needs " + expected +
                                 " (restart a result file with the case it was run with)");
  }
  const std::vector<std::int64_t>& find_in(const std::string& name, long count, std::int64_t lo,
                                           std::int64_t hi) const {
    const std::vector<std::int64_t>& in = find(integers, name, count);
    for (std::size_t k = 0; k < in.size(); ++k)
      if (in[k] < lo || in[k] > hi)
        throw std::invalid_argument("the checkpoint's " + name + " holds " + std::to_string(in[k]) +
                                    (in.size() > 1 ? " at " + std::to_string(k) : std::string()) +
                                    " where this case allows " + std::to_string(lo) + " to " +
                                    std::to_string(hi) + " (restart a result file with the case it was run with)");
    return in;
  }
  template <class V>
  static const V& find(const std::map<std::string, V>& m, const std::string& name, long count) {
    const auto it = m.find(name);
    if (it == m.end())
      throw std::invalid_argument("the checkpoint holds no " + name +
                                  " (restart a result file with the case it was run with)");
    if (count >= 0 && it->second.size() != static_cast<std::size_t>(count))
      throw mismatch(name, it->second.size(), std::to_string(count));
    return it->second;
  }
};

}  // namespace psy
