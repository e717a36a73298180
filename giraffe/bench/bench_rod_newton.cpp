// Benchmark: time per Newton iteration of a cantilever (quadratic elements, dynamic step with a
// tip load), split into assembly and factorisation, for both SuiteSparse backends.
// Usage: bench_rod_newton [--aligned] [--reuse] [elements...]   (default 10 100 1000 10000)
//   default    rod axis (1, 2, 3)/sqrt(14), tip force not in a symmetry plane: a generic 3D
//              tangent with every entry of the 6x6 node blocks non-zero
//   --aligned  rod along z, tip force along x (the original set-up): the planar motion leaves
//              many tangent entries exactly zero
//   --reuse    NewtonDef::reuse_factorization (modified Newton); column "factors" counts the LUs
// Threads: OMP_NUM_THREADS.
#include "giraffe/model.hpp"

#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace giraffe;

int main(int argc, char** argv) {
  std::vector<int> sizes;
  bool aligned = false, reuse = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--aligned") == 0)
      aligned = true;
    else if (std::strcmp(argv[i], "--reuse") == 0)
      reuse = true;
    else
      sizes.push_back(std::atoi(argv[i]));
  }
  if (sizes.empty()) sizes = {10, 100, 1000, 10000};
  std::printf("# %s, %s, %d OpenMP thread(s)\n", aligned ? "aligned" : "generic 3D",
              reuse ? "modified Newton" : "full Newton", omp_get_max_threads());
  std::printf("%-8s %-8s %8s %6s %7s %14s %14s %14s %10s\n", "elements", "solver", "dofs", "iters", "factors",
              "assembly[ms]", "factor[ms]", "total[ms]", "step[ms]");
  const Eigen::Vector3d axis = aligned ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(1, 2, 3).normalized();
  const Eigen::Vector3d force = aligned ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(1, -0.5, 0.2);
  for (int n : sizes) {
    for (LinearSolverType type : {LinearSolverType::klu, LinearSolverType::umfpack}) {
      ModelDef d;
      d.materials.push_back({"steel", 210e9, 0.3, 8000});
      RodDef rod;
      rod.material = 0;
      rod.diameter = 0.005;
      rod.nodes = straight_nodes(Eigen::Vector3d::Zero(), 0.05 * n / 10.0 * axis, n, ElementType::quadratic);
      rod.supports.push_back(SupportDef{});
      d.rods.push_back(rod);
      d.loads.push_back({0, 2 * n, force, Eigen::Vector3d::Zero(), {}});
      d.solver.linear_solver = type;
      d.solver.newton.reuse_factorization = reuse ? giraffe::ReuseFactorization::always : giraffe::ReuseFactorization::never;
      Model m(d);
      int iters = 0, factors = 0;
      const int steps = 5;
      double ta = 0.0, tf = 0.0;
      for (int s = 0; s < steps; ++s) {
        const StepStatus st = m.step(1e-5);
        if (!st.converged) {
          std::fprintf(stderr, "%s\n", st.message.c_str());
          return 1;
        }
        iters += st.newton.iterations;
        factors += st.newton.factorizations;
        ta += st.newton.assembly_seconds;
        tf += st.newton.factor_seconds;
      }
      std::printf("%-8d %-8s %8d %6d %7d %14.3f %14.3f %14.3f %10.3f\n", n,
                  type == LinearSolverType::klu ? "klu" : "umfpack", 6 * (2 * n + 1), iters, factors,
                  1e3 * ta / iters, 1e3 * tf / iters, 1e3 * (ta + tf) / iters, 1e3 * (ta + tf) / steps);
    }
  }
  return 0;
}
