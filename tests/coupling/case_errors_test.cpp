// Every bad input gets one clear message naming the file, the JSON pointer, what was expected
// and what was found. The corpus is tests/data/broken_cases.json.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

#include "coupling/case_reader.hpp"
#include "io/case_keys.hpp"
#include "io/scene_reader.hpp"

using io::CaseError;
using io::Document;
using io::Json;

namespace {

Json corpus() {
  std::ifstream in(std::string(SOURCE_DIR) + "/tests/data/broken_cases.json");
  return Json::parse(in);
}

// Reads a whole case as the host does.
void read_whole_case(Document& doc) {
  const io::RunDef run = io::read_run(doc.root(), doc.file());
  coupling::read_case(doc.root(), run);
  io::reject_unread_keys(doc);
}

Document make_document(const Json& entry, const Json& bases, const std::string& name) {
  if (entry.contains("text")) return Document::from_text(entry["text"].get<std::string>(), name);
  Document doc = Document::from_text(bases.at(entry["base"].get<std::string>()).dump(), name);
  if (entry.contains("set"))
    for (const auto& [pointer, value] : entry["set"].items())
      doc.mutable_json()[Json::json_pointer(pointer)] = value;
  if (entry.contains("remove"))
    for (const auto& pointer : entry["remove"]) {
      const Json::json_pointer p(pointer.get<std::string>());
      doc.mutable_json()[p.parent_pointer()].erase(p.back());
    }
  return doc;
}

}  // namespace

TEST_CASE("the base cases of the corpus are valid", "[io]") {
  const Json data = corpus();
  for (const auto& [name, base] : data["bases"].items()) {
    INFO(name);
    Document doc = Document::from_text(base.dump(), name + ".json");
    REQUIRE_NOTHROW(read_whole_case(doc));
  }
}

TEST_CASE("each broken case gets its message with file and JSON pointer", "[io]") {
  const Json data = corpus();
  REQUIRE(data["cases"].size() >= 40);
  for (const Json& entry : data["cases"]) {
    // found after reading (set-up), or by the executables' edge (misspelt keys named first): tests/cli
    if (entry.value("stage", "") == "set-up") continue;
    const std::string name = entry["name"].get<std::string>();
    const std::string file = "broken/" + name + ".json";
    INFO(name);
    std::string message;
    std::string pointer = "<no error>";
    try {
      Document doc = make_document(entry, data["bases"], file);
      read_whole_case(doc);
    } catch (const CaseError& e) {
      message = e.what();
      pointer = e.pointer();
      CHECK(e.file() == file);
    }
    INFO(message);
    CHECK(pointer == entry["pointer"].get<std::string>());
    CHECK(message.rfind(file + ": ", 0) == 0);
    CHECK_THAT(message, Catch::Contains(entry["message"].get<std::string>()));
  }
}

TEST_CASE("command-line overrides (--set) replace values by JSON pointer before reading", "[io]") {
  Document doc = Document::from_text(R"({"time": {"end": 1, "dt": 0.1}})", "t.json");
  doc.apply_override("/time/dt=0.01");
  doc.apply_override("/output/file=sweep.h5");
  CHECK(doc.json()["time"]["dt"].get<double>() == 0.01);
  CHECK(doc.json()["output"]["file"].get<std::string>() == "sweep.h5");
  CHECK_THROWS_AS(doc.apply_override("time/dt=1"), CaseError);
  CHECK_THROWS_AS(doc.apply_override("/time/dt"), CaseError);
}

TEST_CASE("a rod along an arc: nodes on the circle, equally spaced, mid-nodes included", "[io]") {
  // The 45-degree bend of cases/12_bathe_bend: radius 100 about (0, 100, 0), axis z.
  const std::string text = R"({"solver": {"analysis": "static"},
    "rods": [{"from": [0, 0, 0], "arc": {"center": [0, 100, 0], "axis": [0, 0, 2], "angle": 45},
              "elements": 8, "element": "quadratic",
              "section": {"EA": 1, "GA": 1, "EI": 1, "GJ": 1, "rhoA": 1, "rhoI": 1, "radius": 1}}]})";
  Document doc = Document::from_text(text, "arc.json");
  const io::RunDef run = io::read_run(doc.root(), doc.file());
  const coupling::CaseDef c = coupling::read_case(doc.root(), run);
  const auto& nodes = c.rods.rods.at(0).nodes;
  REQUIRE(nodes.size() == 17);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const double phi = std::numbers::pi / 4.0 * static_cast<double>(i) / 16.0;
    CHECK((nodes[i] - Eigen::Vector3d(100 * std::sin(phi), 100 * (1 - std::cos(phi)), 0)).norm() < 1e-12);
  }
  Document both = Document::from_text(
      R"({"time": {"end": 1}, "rods": [{"from": [0, 0, 0], "to": [1, 0, 0], "elements": 2,
          "arc": {"center": [0, 1, 0], "axis": [0, 0, 1], "angle": 90}, "material": "m", "diameter": 1}]})",
      "both.json");
  CHECK_THROWS_WITH(coupling::read_case(both.root(), io::read_run(both.root(), both.file())),
                    Catch::Contains("give either \"to\" or \"arc\", not both"));
}
