#pragma once
// Linear rod element (RodModel::linear): the exact element (element.hpp) linearised about its
// reference configuration. K0 is the exact tangent at zero increments with the reference frames
// (the geometric part vanishes with the stresses), M0 the plain mass matrix there; a linear
// element's internal force is K0 d and its inertia M0 [a; omega dot] (assembly.cpp), with
// d_a = [x_a + Delta u_a - X_a; theta_a + Delta alpha_a] (linear_rod.hpp). Rigid translations are in
// K0's null space.

#include "element.hpp"

#include <Eigen/Core>

#include <array>
#include <unordered_map>
#include <vector>

namespace giraffe {

struct LinearElement {
  Eigen::MatrixXd k0, m0;  ///< 6 NN x 6 NN, element DOF order of RodElement
  /// K0 by columns, each padded with zeros to padded_rows(NN) rows (apply_k0 in
  /// linear_element.cpp: whole vector registers, the sums kept in them).
  std::vector<double> k0_padded;
  static constexpr int padded_rows(int nodes) { return (6 * nodes + 3) / 4 * 4; }
  /// M0 in its block form (RodElement::mass_matrix): node pair (a, b) holds m_ab I on the
  /// translations and J_ab on the rotations, nothing between them; index a NN + b.
  std::array<double, 9> mass_translation{};
  std::array<Eigen::Matrix3d, 9> mass_rotation{};

  /// The forces at d, acc, vel (one Newton assembly): internal K0 d, inertial M0 acc, Rayleigh
  /// alpha M0 vel + beta K0 vel (the element's C = alpha M0 + beta K0), K0 read once for d and
  /// vel (padded columns, the sums in registers, cloned for the machine's vector width) and M0
  /// applied by blocks: the cost of a sieve screen's assembly.
  template <int NN>
  struct Forces {
    typename RodElement<NN>::Vec internal, inertial, damping;
  };
  template <int NN>
  void forces(const typename RodElement<NN>::Vec& d, const typename RodElement<NN>::Vec& acc,
              const typename RodElement<NN>::Vec& vel, double alpha, double beta, Forces<NN>& out) const;
};

/// The distinct linearisations of a model's elements. Elements of one section, length and
/// orientation (the straight rods of a screen or a lawn) share one K0 and M0, so that an element
/// pass reads a few kB of matrices that stay in cache instead of 3.3 kB per element from memory
/// (a sieve screen: 2 forms for 2520 elements, its element passes about 3x faster).
struct LinearForms {
  std::vector<LinearElement> forms;
  std::vector<int> of_element;  ///< per element: its form, or -1 (not linearised)
  std::unordered_multimap<std::size_t, int> by_hash;  ///< forms by the hash of their rounded entries
};

/// Appends element `lin` to `forms`: the index of an existing form whose K0 and M0 agree with it to
/// 1e-12 of their largest entries (round-off of the same geometry), else of `lin` as a new form.
void add_linear_form(LinearForms& forms, LinearElement&& lin);
/// Appends an element without a linearisation.
inline void add_no_linear_form(LinearForms& forms) { forms.of_element.push_back(-1); }

/// The linear element of K0 and M0 (12 x 12 or 18 x 18, RodElement's DOF order), with the padded
/// K0 and M0's blocks that LinearElement::forces reads.
LinearElement make_linear_element(Eigen::MatrixXd k0, Eigen::MatrixXd m0);

/// K0 and M0 of an element that is still in its reference state (reference node positions xr).
template <int NN>
LinearElement linearise(const RodElement<NN>& el, const RodSection& section, const SectionInertia& inertia,
                        const std::array<Eigen::Vector3d, NN>& xr);

}  // namespace giraffe
