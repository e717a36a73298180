#pragma once
// Effective properties of a contacting pair, Eq. (8), (11) and the rigid-wall limit Eq. (12)
// (with the errata: E* = E_i / (1 - nu_i^2) for a rigid wall).
namespace psy {

// Everything a contact law needs to know about the pair besides its kinematics.
struct PairProperties {
  double radius = 0.0;         // r* [m]
  double modulus = 0.0;        // E* [Pa]
  double shear_modulus = 0.0;  // G* [Pa], Mindlin: 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j
  double mass = 0.0;           // m* [kg]
  double damping_ratio = 0.0;  // xi of Eq. (10) [-]
  double friction = 0.0;       // mu_d of Eq. (13) [-]
};

// Eq. (8), left: r* = r_i r_j / (r_i + r_j) [m].
inline double effective_radius(double ri, double rj) { return ri * rj / (ri + rj); }

// Eq. (11): m* = m_i m_j / (m_i + m_j) [kg].
inline double effective_mass(double mi, double mj) { return mi * mj / (mi + mj); }

// Eq. (8), right: E* = E_i E_j / (E_j (1 - nu_i^2) + E_i (1 - nu_j^2)) [Pa].
inline double effective_modulus(double Ei, double nui, double Ej, double nuj) {
  return Ei * Ej / (Ej * (1.0 - nui * nui) + Ei * (1.0 - nuj * nuj));
}

// Eq. (12) (errata): the limit E_j -> infinity of Eq. (8), E* = E_i / (1 - nu_i^2) [Pa].
inline double rigid_wall_modulus(double Ei, double nui) { return Ei / (1.0 - nui * nui); }

// Mindlin's effective shear modulus with G = E / (2 (1 + nu)) [Pa].
inline double effective_shear_modulus(double Ei, double nui, double Ej, double nuj) {
  const double Gi = Ei / (2.0 * (1.0 + nui)), Gj = Ej / (2.0 * (1.0 + nuj));
  return 1.0 / ((2.0 - nui) / Gi + (2.0 - nuj) / Gj);
}

// Rigid-wall limit of effective_shear_modulus: G* = G_i / (2 - nu_i) [Pa].
inline double rigid_wall_shear_modulus(double Ei, double nui) {
  return Ei / (2.0 * (1.0 + nui)) / (2.0 - nui);
}

}  // namespace psy
