// The default thread count (coupling::threads_that_pay): threads only where the work per step
// pays for them; the reason names the work.
#include <catch2/catch.hpp>

#include <string>

#include "coupling/thread_choice.hpp"
#include "coupling_cases.hpp"

namespace {

bool mentions(const std::string& reason, const std::string& what) { return reason.find(what) != std::string::npos; }

}  // namespace

TEST_CASE("threads: one grain on a 10-element rod (6.1) runs on one thread", "[coupling][threads]") {
  const coupling::CaseDef c = coupling_test::paper_6_1_elastic(1e-6, 1e-3);
  const io::ThreadChoice t = coupling::threads_that_pay(2, 1, c.rods);
  CHECK(t.threads == 1);
  CHECK(mentions(t.reason, "10 rod elements in 1 rod"));
  CHECK(mentions(t.reason, "1 grain is too few"));
}

TEST_CASE("threads: many independent rods (6.2: 30 rods of 20 elements) use every core", "[coupling][threads]") {
  giraffe::ModelDef rods;
  rods.materials.push_back({"nylon", 1e9, 0.45, 1300});
  for (int k = 0; k < 30; ++k)
    rods.rods.push_back(coupling_test::straight_rod("r", {0.01 * k, 0, 0}, {0.01 * k, 0, 0.05}, 20, 0.005, true));
  CHECK(coupling::threads_that_pay(2, 48, rods).threads == 2);
  CHECK(coupling::threads_that_pay(1, 48, rods).threads == 1);
  rods.rods.resize(5);  // 100 elements: too little
  CHECK(coupling::threads_that_pay(2, 48, rods).threads == 1);
}

TEST_CASE("threads: grains above psy's parallel cut-off use every core, with or without rods", "[coupling][threads]") {
  const giraffe::ModelDef none;
  CHECK(coupling::threads_that_pay(2, 2 * psy::min_parallel_items, none).threads == 1);
  CHECK(coupling::threads_that_pay(2, 2 * psy::min_parallel_items + 1, none).threads == 2);
  const coupling::CaseDef c = coupling_test::paper_6_1_elastic(1e-6, 1e-3);
  const io::ThreadChoice t = coupling::threads_that_pay(4, 10000, c.rods);
  CHECK(t.threads == 4);
  CHECK(mentions(t.reason, "10000 grains share psy's loops"));
}
