// Linear elastic rod section and the circular-section constants (FORMULATION.md §4).
#include "giraffe/section.hpp"

#include <numbers>
#include <stdexcept>

namespace giraffe {

LinearElasticSection::LinearElasticSection(const Vector6d& diagonal) : d_(diagonal) {
  if ((d_.array() <= 0.0).any()) throw std::invalid_argument("rod section: stiffness constants must be > 0");
}

SectionResponse LinearElasticSection::respond(const Vector6d& strain) const {
  const Vector6d stress = d_.cwiseProduct(strain);
  return {stress, d_.asDiagonal().toDenseMatrix(), 0.5 * stress.dot(strain)};
}

SectionDef section_constants(const RodDef& rod, const std::vector<MaterialDef>& materials) {
  if (rod.section) return *rod.section;
  if (rod.material < 0 || rod.material >= static_cast<int>(materials.size()))
    throw std::invalid_argument("rod '" + rod.name + "': needs a material or a section");
  if (rod.diameter <= 0.0) throw std::invalid_argument("rod '" + rod.name + "': diameter must be > 0");
  const MaterialDef& m = materials[static_cast<std::size_t>(rod.material)];
  const double d = rod.diameter;
  const double area = std::numbers::pi * d * d / 4.0;
  const double inertia = std::numbers::pi * d * d * d * d / 64.0;
  const double shear_modulus = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  SectionDef s;
  s.EA = m.youngs_modulus * area;
  s.GA1 = s.GA2 = rod.shear_factor * shear_modulus * area;
  s.EI1 = s.EI2 = m.youngs_modulus * inertia;
  s.GJ = shear_modulus * 2.0 * inertia;
  s.rhoA = m.density * area;
  s.rhoI1 = s.rhoI2 = m.density * inertia;
  s.radius = 0.5 * d;
  return s;
}

}  // namespace giraffe
