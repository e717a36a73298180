// Restart checkpoints of giraffe (Model::save_state / restore_state): the committed state a step
// reads (RodState, the elements' frames, the EnergyLedger), as named arrays of StateArrays.
#include "model_impl.hpp"

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace giraffe {

namespace {

// Flattening of fixed-size Eigen objects and doubles into a checkpoint's array of reals.
template <class T>
constexpr long width() {
  if constexpr (std::is_arithmetic_v<T>) return 1;
  else return T::SizeAtCompileTime;
}

template <class T>
void put(StateArrays& out, const std::string& name, const std::vector<T>& v) {
  std::vector<double>& r = out.reals[name];
  r.clear();
  for (const T& x : v) {
    if constexpr (std::is_arithmetic_v<T>) r.push_back(static_cast<double>(x));
    else r.insert(r.end(), x.data(), x.data() + width<T>());
  }
}

void put(StateArrays& out, const std::string& name, const VectorXd& v) { out.reals[name].assign(v.data(), v.data() + v.size()); }

const std::vector<double>& reals(const StateArrays& in, const std::string& name, long count) {
  const auto it = in.reals.find(name);
  if (it == in.reals.end() || static_cast<long>(it->second.size()) != count)
    throw std::invalid_argument("the checkpoint's rod state " + name + " does not fit this case's model (" +
                                std::to_string(count) + " values expected; restart with the case it was run with)");
  return it->second;
}

template <class T>
void get(const StateArrays& in, const std::string& name, std::vector<T>& v) {
  const double* p = reals(in, name, static_cast<long>(v.size()) * width<T>()).data();
  for (T& x : v) {
    if constexpr (std::is_arithmetic_v<T>) x = static_cast<T>(*p);
    else std::copy(p, p + width<T>(), x.data());
    p += width<T>();
  }
}

void get(const StateArrays& in, const std::string& name, VectorXd& v) {
  const std::vector<double>& r = reals(in, name, v.size());
  std::copy(r.begin(), r.end(), v.data());
}

// A single integer entry within [lo, hi] (a count or a flag of this model).
std::int64_t integer(const StateArrays& in, const std::string& name, std::int64_t lo, std::int64_t hi) {
  const auto it = in.integers.find(name);
  if (it == in.integers.end() || it->second.size() != 1)
    throw std::invalid_argument("the checkpoint holds no rod " + name + " (restart with the case it was run with)");
  if (it->second[0] < lo || it->second[0] > hi)
    throw std::invalid_argument("the checkpoint's rod " + name + " holds " + std::to_string(it->second[0]) +
                                " where this case allows " + std::to_string(lo) + " to " + std::to_string(hi));
  return it->second[0];
}

// Whether rod r of this model may hold `flag` for `name`: 0 or 1, and solved_linear set only
// where the rod has linear elements (RodModel::linear always, automatic until its limit).
bool flag_fits(const Topology& topo, const std::string& name, std::size_t r, std::int64_t flag) {
  if (flag != 0 && flag != 1) return false;
  const RodModel model = topo.def.rods[r].model;
  const bool has_linear = model == RodModel::linear || model == RodModel::automatic;
  if (!has_linear) return flag == 0;
  return name != "solved_linear" || model == RodModel::automatic || flag == 1;
}

// The elements' frames in element order: Lambda_i and k_i per Gauss point, Lambda_i per mass point.
template <int NN>
void put_frames(std::vector<double>& out, const std::vector<RodElement<NN>>& elements) {
  for (const RodElement<NN>& e : elements) {
    const typename RodElement<NN>::Frames f = e.frames();
    for (std::size_t g = 0; g < f.lambda.size(); ++g) {
      out.insert(out.end(), f.lambda[g].data(), f.lambda[g].data() + 9);
      out.insert(out.end(), f.k[g].data(), f.k[g].data() + 3);
    }
    for (const Matrix3d& l : f.mass_lambda) out.insert(out.end(), l.data(), l.data() + 9);
  }
}

template <int NN>
const double* get_frames(const double* p, std::vector<RodElement<NN>>& elements) {
  for (RodElement<NN>& e : elements) {
    typename RodElement<NN>::Frames f = e.frames();
    for (std::size_t g = 0; g < f.lambda.size(); ++g, p += 12) {
      std::copy(p, p + 9, f.lambda[g].data());
      std::copy(p + 9, p + 12, f.k[g].data());
    }
    for (Matrix3d& l : f.mass_lambda) {
      std::copy(p, p + 9, l.data());
      p += 9;
    }
    e.set_frames(f);
  }
  return p;
}

// The per-node state and the ledger's arrays by name, for save and restore alike.
template <class State, class Ledger, class F>
void each_array(State& s, Ledger& l, F&& f) {
  f("x", s.x), f("triad", s.triad), f("v", s.v), f("a", s.acc), f("a_hat", s.acc_hat);
  f("w", s.w), f("wdot", s.wdot), f("wdot_hat", s.wdot_hat);
  f("last_load", l.last_load), f("last_extra_force", l.last_extra_force);
  f("last_reaction_force", l.last_reaction_force), f("last_damping_force", l.last_damping_force);
  f("element_strain", l.element_strain), f("element_kinetic", l.element_kinetic);
  f("element_contact", l.element_contact), f("element_contact_power", l.element_contact_power);
  f("node_extra_energy", l.node_extra_energy), f("node_extra_power", l.node_extra_power);
}

std::vector<double> energy_values(const Energies& e) {
  return {e.kinetic, e.strain, e.contact, e.dissipated, e.external_work,
          e.external_contribution_work, e.external_contribution_potential, e.external_contribution_dissipated};
}

}  // namespace

void Model::save_state(StateArrays& out) {
  const RodState& s = impl_->state;
  const EnergyLedger& l = impl_->ledger;
  each_array(s, l, [&](const char* name, const auto& v) { put(out, name, v); });
  std::vector<double> frames;
  put_frames(frames, s.el2);
  put_frames(frames, s.el3);
  out.reals["element_frames"] = frames;
  out.reals["t"] = {s.t};
  out.integers["step_count"] = {s.step_count};
  out.integers["initial_acceleration_done"] = {s.initial_acceleration_done ? 1 : 0};
  std::vector<double> refs;
  for (const RunningReferences& r : s.references) refs.insert(refs.end(), {r.force, r.moment, r.du, r.da, r.energy});
  out.reals["newton_references"] = refs;
  std::vector<std::int64_t>& pairs = out.integers["active_pairs"];
  pairs.clear();
  for (const auto& p : s.active_pairs) pairs.insert(pairs.end(), {p[0], p[1]});
  std::vector<Eigen::Matrix<double, 6, 1>> reactions;
  for (const SupportReaction& r : s.reactions) reactions.push_back(r.values);
  put(out, "reactions", reactions);
  out.integers["linear_limit_passed"].assign(s.linear_limit_passed.begin(), s.linear_limit_passed.end());
  out.integers["solved_linear"].assign(s.solved_linear.begin(), s.solved_linear.end());
  std::vector<std::int64_t>& rigid = out.integers["rigid"];
  rigid.clear();
  for (int p : impl_->topo.rigid_of_rod) rigid.push_back(p >= 0 ? 1 : 0);
  out.reals["energy"] = energy_values(l.energy);
  // The caches that cannot be saved go in the saving run too (see model.hpp).
  impl_->spaces = SpaceCache{};
}

void Model::restore_state(const StateArrays& in) {
  RodState& s = impl_->state;
  EnergyLedger& l = impl_->ledger;
  each_array(s, l, [&](const char* name, auto& v) { get(in, name, v); });
  s.set_rotations(impl_->topo.reference_triad);
  const long per2 = RodElement<2>::kGauss * 12 + RodElement<2>::kMassPoints * 9;
  const long per3 = RodElement<3>::kGauss * 12 + RodElement<3>::kMassPoints * 9;
  const double* p = reals(in, "element_frames", static_cast<long>(s.el2.size()) * per2 +
                                                    static_cast<long>(s.el3.size()) * per3).data();
  p = get_frames(p, s.el2);
  get_frames(p, s.el3);
  s.t = reals(in, "t", 1)[0];
  s.step_count = static_cast<int>(integer(in, "step_count", 0, std::numeric_limits<int>::max()));
  s.initial_acceleration_done = integer(in, "initial_acceleration_done", 0, 1) != 0;
  const std::vector<double>& refs = reals(in, "newton_references", 5 * static_cast<long>(s.references.size()));
  for (std::size_t r = 0; r < s.references.size(); ++r)
    s.references[r] = {refs[5 * r], refs[5 * r + 1], refs[5 * r + 2], refs[5 * r + 3], refs[5 * r + 4]};
  const auto pairs = in.integers.find("active_pairs");
  if (pairs == in.integers.end() || pairs->second.size() % 2 != 0)
    throw std::invalid_argument("the checkpoint holds no rod-rod pairs (restart with the case it was run with)");
  s.active_pairs.clear();
  const auto elements = static_cast<std::int64_t>(impl_->topo.elements.size());
  for (std::size_t k = 0; k < pairs->second.size(); k += 2) {
    const std::int64_t a = pairs->second[k], b = pairs->second[k + 1];
    if (a < 0 || b < 0 || a >= elements || b >= elements)
      throw std::invalid_argument("the checkpoint's rod-rod pairs name elements this case does not have");
    s.active_pairs.push_back({static_cast<int>(a), static_cast<int>(b)});
  }
  std::vector<Eigen::Matrix<double, 6, 1>> reactions(s.reactions.size());
  get(in, "reactions", reactions);
  for (std::size_t k = 0; k < reactions.size(); ++k) s.reactions[k].values = reactions[k];
  // (a checkpoint from before per-rod models has none: every rod is exact there)
  for (auto [name, flags] : {std::pair{"linear_limit_passed", &s.linear_limit_passed}, std::pair{"solved_linear", &s.solved_linear}}) {
    const auto saved = in.integers.find(name);
    if (saved == in.integers.end()) continue;
    if (saved->second.size() != flags->size())
      throw std::invalid_argument(std::string("the checkpoint's ") + name + " flags do not match this case's rods");
    for (std::size_t r = 0; r < flags->size(); ++r)
      if (!flag_fits(impl_->topo, name, r, saved->second[r]))
        throw std::invalid_argument(std::string("the checkpoint's ") + name + " flag " +
                                    std::to_string(saved->second[r]) + " of rod \"" + impl_->topo.def.rods[r].name +
                                    "\" does not fit this case's rod model (restart with the case it was run with)");
    for (std::size_t r = 0; r < flags->size(); ++r) (*flags)[r] = saved->second[r] != 0 ? 1 : 0;
  }
  // RodModel::rigid changes what the state means: the rods must be rigid where they were (a
  // checkpoint from before rigid rods has none)
  const auto rigid = in.integers.find("rigid");
  for (std::size_t r = 0; r < impl_->topo.rigid_of_rod.size(); ++r) {
    const bool was = rigid != in.integers.end() && r < rigid->second.size() && rigid->second[r] != 0;
    if (was == (impl_->topo.rigid_of_rod[r] >= 0)) continue;
    throw std::invalid_argument("the checkpoint's rod \"" + impl_->topo.def.rods[r].name + "\" was " +
                                (was ? "rigid and this case's is not" : "not rigid and this case's is") +
                                " (restart with the case it was run with)");
  }
  const std::vector<double>& e = reals(in, "energy", 8);
  l.energy = {e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7]};
  impl_->spaces = SpaceCache{};
}

}  // namespace giraffe
