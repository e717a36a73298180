#pragma once
// Linear rod element (RodModel::linear): the exact element (element.hpp) linearised about its
// reference configuration. K0 is the exact tangent at zero increments with the reference frames
// (the geometric part vanishes with the stresses), M0 the plain mass matrix there; a linear
// element's internal force is K0 d and its inertia M0 [a; omega dot], with
// d_a = [x_a + Delta u_a - X_a; theta_a + Delta alpha_a] (linear_rod.hpp). Rigid translations are in
// K0's null space.

#include "element.hpp"

#include <Eigen/Core>

#include <array>

namespace giraffe {

struct LinearElement {
  Eigen::MatrixXd k0, m0;  ///< 6 NN x 6 NN, element DOF order of RodElement

  /// r += K0 d, *k += K0; returns the strain energy d.K0 d / 2 [J].
  template <int NN>
  double internal(const typename RodElement<NN>::Vec& d, typename RodElement<NN>::Vec& r,
                  typename RodElement<NN>::Mat* k) const;
  /// r += M0 acc, *k += c_a M0 (no gyroscopic term: it is second order).
  template <int NN>
  void inertia(const typename RodElement<NN>::Vec& acc, double c_a, typename RodElement<NN>::Vec& r,
               typename RodElement<NN>::Mat* k) const;
};

/// K0 and M0 of an element that is still in its reference state (reference node positions xr).
template <int NN>
LinearElement linearise(const RodElement<NN>& el, const RodSection& section, const SectionInertia& inertia,
                        const std::array<Eigen::Vector3d, NN>& xr);

}  // namespace giraffe
