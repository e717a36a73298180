// Benchmark: time per Newton iteration of a cantilever (quadratic elements, dynamic step with a
// tip load), split into assembly and factorisation, for both SuiteSparse backends.
// Usage: bench_rod_newton [elements...]   (default 10 100 1000 10000)
#include "giraffe/model.hpp"

#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace giraffe;

int main(int argc, char** argv) {
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {10, 100, 1000, 10000};
  std::printf("%-8s %-8s %8s %6s %14s %14s %14s\n", "elements", "solver", "dofs", "iters", "assembly[ms]",
              "factor[ms]", "total[ms]");
  for (int n : sizes) {
    for (LinearSolverType type : {LinearSolverType::klu, LinearSolverType::umfpack}) {
      ModelDef d;
      d.materials.push_back({"steel", 210e9, 0.3, 8000});
      RodDef rod;
      rod.material = 0;
      rod.diameter = 0.005;
      rod.nodes = straight_nodes(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.05 * n / 10.0), n, ElementType::quadratic);
      rod.supports.push_back(SupportDef{});
      d.rods.push_back(rod);
      d.loads.push_back({0, 2 * n, Eigen::Vector3d(1.0, 0, 0), Eigen::Vector3d::Zero(), {}});
      d.solver.linear_solver = type;
      Model m(d);
      int iters = 0;
      double ta = 0.0, tf = 0.0;
      for (int s = 0; s < 5; ++s) {
        const StepStatus st = m.step(1e-5);
        if (!st.converged) {
          std::fprintf(stderr, "%s\n", st.message.c_str());
          return 1;
        }
        iters += st.newton.iterations;
        ta += st.newton.assembly_seconds;
        tf += st.newton.factor_seconds;
      }
      std::printf("%-8d %-8s %8d %6d %14.3f %14.3f %14.3f\n", n, type == LinearSolverType::klu ? "klu" : "umfpack",
                  6 * (2 * n + 1), iters, 1e3 * ta / iters, 1e3 * tf / iters, 1e3 * (ta + tf) / iters);
    }
  }
  return 0;
}
