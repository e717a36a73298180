#pragma once
// CaseDef builders for the coupling tests: shipped cases read from their files, and rods by hand.
#include <sstream>
#include <string>
#include <vector>

#include "coupling/case_reader.hpp"
#include "coupling/coupling_def.hpp"

namespace coupling_test {

// A straight clamped (or free) rod from `from` to `to`.
inline giraffe::RodDef straight_rod(const char* name, const Eigen::Vector3d& from,
                                    const Eigen::Vector3d& to, int elements, double diameter,
                                    bool clamped) {
  giraffe::RodDef rod;
  rod.name = name;
  rod.material = 0;
  rod.diameter = diameter;
  rod.element = giraffe::ElementType::quadratic;
  rod.nodes = giraffe::straight_nodes(from, to, elements, rod.element);
  if (clamped) rod.supports.push_back(giraffe::SupportDef{});  // node 0, all six DOFs
  return rod;
}

// A shipped case as the host reads it (SOURCE_DIR-relative path), with --set overrides.
inline coupling::CaseDef shipped_case(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string file = std::string(SOURCE_DIR) + "/" + path;
  io::Document doc = io::Document::from_file(file);
  for (const std::string& o : overrides) doc.apply_override(o);
  return coupling::read_case(doc.root(), io::read_run(doc.root(), file));
}

// Example 6.1 (elastic), cases/paper/6.1_elastic: grain d 0.02 m at 60 m/s on a clamped steel
// rod d 0.005 m, L 0.05 m, 10 quadratic elements; eps_n 1.41e7 N/m, drag c_F = 0.005 N s/m.
inline coupling::CaseDef paper_6_1_elastic(double dt, double end) {
  const auto number = [](double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return o.str();
  };
  return shipped_case("cases/paper/6.1_elastic/case.json",
                      {"/time/dt=" + number(dt), "/time/end=" + number(end),
                       "/time/output_interval=" + number(end / 100)});
}

}  // namespace coupling_test
