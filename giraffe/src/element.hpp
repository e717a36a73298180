#pragma once
// Geometrically exact rod element with NN = 2 or 3 nodes (FORMULATION.md §3-§8, §11).
// Residual + tangent only; the constitutive law comes from a RodSection passed in, the mass
// data from a SectionInertia: the element holds geometry and Gauss-point state, no constants.
//
// Element DOF order: node a -> [Delta u_a (3), Delta alpha_a (3)], spatial components.

#include "giraffe/section.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace giraffe {

/// Trial increments of one step and the committed positions (configuration i).
template <int NN>
struct ElementTrial {
  std::array<Eigen::Vector3d, NN> x;       ///< committed node positions x_i [m]
  std::array<Eigen::Vector3d, NN> du;      ///< Delta u_a [m]
  std::array<Eigen::Vector3d, NN> dalpha;  ///< Delta alpha_a (Rodrigues increment)
};

/// Nodal data for the inertia terms (FORMULATION.md §8), written so the element needs no Newmark
/// constants: v_{i+1} = c_v Delta u + v_pred, a_{i+1} = c_a Delta u + a_pred, and the same for
/// the spatial w~ = c_v Delta alpha + w_pred and a~ = c_a Delta alpha + wdot_pred.
template <int NN>
struct ElementRates {
  double c_v = 0.0;  ///< d v / d Delta u [1/s]
  double c_a = 0.0;  ///< d a / d Delta u [1/s^2]
  std::array<Eigen::Vector3d, NN> v_pred, a_pred, w_pred, wdot_pred;
};

template <int NN>
class RodElement {
 public:
  static constexpr int kNodes = NN;
  static constexpr int kGauss = NN - 1;  ///< reduced rule for stiffness (FORMULATION.md §11)
  static constexpr int kMassPoints = NN; ///< exact rule for the consistent mass
  static constexpr int kDofs = 6 * NN;
  using Vec = Eigen::Matrix<double, kDofs, 1>;
  using Mat = Eigen::Matrix<double, kDofs, kDofs>;

  /// xr: reference node positions; triads: reference nodal triads (t3 ~ tangent), FORMULATION.md §11.
  RodElement(const std::array<Eigen::Vector3d, NN>& xr, const std::array<Eigen::Matrix3d, NN>& triads);

  /// Internal force r (added to `r`) and tangent (added to `*k` if not null); returns the strain
  /// energy [J] at the trial state.
  double internal(const RodSection& section, const ElementTrial<NN>& t, Vec& r, Mat* k) const;
  /// Inertia force and tangent (added). Returns nothing: kinetic energy is separate.
  void inertia(const SectionInertia& m, const ElementTrial<NN>& t, const ElementRates<NN>& rates,
               Vec& r, Mat* k) const;
  /// Kinetic energy [J] at the committed state for nodal v, omega (spatial).
  double kinetic_energy(const SectionInertia& m, const std::array<Eigen::Vector3d, NN>& v,
                        const std::array<Eigen::Vector3d, NN>& w) const;
  /// Plain mass matrix M0 = int N^T diag(rhoA I, J_i) N ds at the committed state (Rayleigh).
  Mat mass_matrix(const SectionInertia& m) const;
  /// Consistent nodal loads of a distributed force f [N/m] (gravity: rhoA g).
  Vec distributed_load(const Eigen::Vector3d& f) const;
  /// Accept the trial increments (FORMULATION.md §7): Lambda_i <- Q(Delta alpha_g) Lambda_i, k_i <- k_{i+1}.
  void commit(const ElementTrial<NN>& t);

  /// The committed frame state, all that commit changes (a checkpoint saves it): Lambda_i and
  /// k_i per Gauss point, Lambda_i per mass point.
  struct Frames {
    std::array<Eigen::Matrix3d, kGauss> lambda;
    std::array<Eigen::Vector3d, kGauss> k;
    std::array<Eigen::Matrix3d, kMassPoints> mass_lambda;
  };
  Frames frames() const;
  void set_frames(const Frames& f);

  /// max over Gauss points of |Gamma_0 - e3| (triad alignment check, FORMULATION.md §12).
  double triad_misalignment() const;


 private:
  struct GaussPoint {
    std::array<double, NN> n{};   ///< shape functions
    std::array<double, NN> dn{};  ///< d/ds of the shape functions [1/m]
    double wj = 0.0;              ///< weight * J [m]
    Eigen::Matrix3d lambda;       ///< Lambda_i
    Eigen::Vector3d k;            ///< k_i (material curvature)
    Eigen::Vector3d gamma0;       ///< Gamma_0 = Lambda_r^T z_r'
    Eigen::Vector3d kappa0;       ///< K_0
  };
  struct MassPoint {
    std::array<double, NN> n{};
    double wj = 0.0;
    Eigen::Matrix3d lambda;  ///< Lambda_i
  };
  std::array<GaussPoint, kGauss> gauss_;
  std::array<MassPoint, kMassPoints> mass_;
};

extern template class RodElement<2>;
extern template class RodElement<3>;

}  // namespace giraffe
