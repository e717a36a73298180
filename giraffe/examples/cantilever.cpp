// giraffe alone: a steel cantilever under a tip load, against Euler-Bernoulli's P L^3 / (3 E I).
#include <cmath>
#include <cstdio>
#include <numbers>

#include "giraffe/model.hpp"

int main() {
  giraffe::ModelDef def;
  def.materials.push_back({"steel", 210e9, 0.3, 7850});  // E [Pa], nu, rho [kg/m^3]
  giraffe::RodDef rod;
  rod.name = "beam";
  rod.material = 0;
  rod.diameter = 0.01;                                    // [m]
  rod.nodes = giraffe::straight_nodes({0, 0, 0}, {1, 0, 0}, 10, giraffe::ElementType::quadratic);
  rod.supports.push_back(giraffe::SupportDef{});          // node 0 clamped: all six DOFs
  def.rods.push_back(rod);
  giraffe::LoadDef tip;
  tip.node = static_cast<int>(rod.nodes.size()) - 1;
  tip.force = {0, 0, -1.0};                               // [N]
  def.loads.push_back(tip);
  def.solver.analysis = giraffe::Analysis::static_analysis;
  giraffe::Model model(def);
  if (!model.solve_static(1).converged) return 1;
  const double I = std::numbers::pi * std::pow(0.01, 4) / 64.0;
  std::printf("tip deflection %.6e m, Euler-Bernoulli %.6e m\n", -model.position(tip.node).z(),
              1.0 / (3.0 * 210e9 * I));
}
