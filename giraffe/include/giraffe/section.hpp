#pragma once
// Section law, kept apart from the elements (STYLE.md item 5): strains -> stresses + tangent.
// Strain ordering [eta1, eta2, eta3, kappa1, kappa2, kappa3], material (back-rotated) components,
// axis along t3 (FORMULATION.md §4, §12).

#include "giraffe/model_def.hpp"

#include <Eigen/Core>

namespace giraffe {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct SectionResponse {
  Vector6d stress;  ///< [n_r; m_r]: [N, N, N, N m, N m, N m]
  Matrix6d tangent; ///< d stress / d strain
  double energy = 0.0; ///< strain energy density per unit length [J/m]
};

/// Constitutive law of a rod section.
class RodSection {
 public:
  virtual ~RodSection() = default;
  virtual SectionResponse respond(const Vector6d& strain) const = 0;
};

/// Linear elastic section, D = diag(GA1, GA2, EA, EI1, EI2, GJ).
class LinearElasticSection final : public RodSection {
 public:
  explicit LinearElasticSection(const Vector6d& diagonal);
  SectionResponse respond(const Vector6d& strain) const override;
  const Vector6d& diagonal() const { return d_; }

 private:
  Vector6d d_;
};

/// Mass data of a section (per unit length).
struct SectionInertia {
  double rhoA = 0.0;                                   ///< [kg/m]
  Eigen::Vector3d rhoJ = Eigen::Vector3d::Zero();      ///< diag(rhoI1, rhoI2, rhoI1 + rhoI2) [kg m]
};

/// Section constants of a rod: explicit ones, or a solid circle of the material and diameter
/// (A = pi d^2/4, I = pi d^4/64, J = 2I, GA = k_s G A). Throws on incomplete data.
SectionDef section_constants(const RodDef& rod, const std::vector<MaterialDef>& materials);

}  // namespace giraffe
