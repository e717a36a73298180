// The bounds checked before a run (cases/README.md, "Limits"): steps, frames, result-file size, the
// frame interval rounded up to the step, the result-file lock, duplicate keys.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include "io/file_lock.hpp"
#include "io/json_input.hpp"
#include "io/result_file.hpp"
#include "io/run_limits.hpp"
#include "io/run_loop.hpp"

using namespace io;

namespace {

RunDef run_of(double end, double interval) {
  RunDef run;
  run.case_file = "c.json";
  run.end = end;
  run.output_interval = interval;
  run.has_time = true;
  run.output_file = (std::filesystem::temp_directory_path() / "run_limits.h5").string();
  return run;
}

std::string refusal(const RunDef& run, double dt, const CaseSize& size, bool force) {
  try {
    plan_run(run, dt, size, force);
  } catch (const CaseError& e) {
    return e.pointer() + " | " + e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a frame interval below the step is rounded up to the step, with a note", "[io][limits]") {
  const RunPlan plan = plan_run(run_of(1.0, 1e-9), 1e-3, grain_case_size(10), false);
  CHECK(plan.output_interval == 1e-3);
  REQUIRE(plan.notes.size() == 1);
  CHECK_THAT(plan.notes[0], Catch::Contains("rounded up to the step"));
  CHECK(plan_run(run_of(1.0, 1e-2), 1e-3, grain_case_size(10), false).notes.empty());
}

TEST_CASE("steps, frames and file size past their limits are refused unless forced", "[io][limits]") {
  const CaseSize small = grain_case_size(10);
  CHECK_THAT(refusal(run_of(1.0, 0.1), 1e-10, small, false), Catch::StartsWith("/time/dt | ") &&
                                                                 Catch::Contains("1e+10 steps"));
  CHECK(refusal(run_of(1.0, 0.1), 1e-10, small, true).empty());
  CHECK_THAT(refusal(run_of(1.0, 1e-6), 1e-6, small, false),
             Catch::StartsWith("/time/output_interval | ") && Catch::Contains("1e+06 frames"));
  CHECK(refusal(run_of(1.0, 1e-5), 1e-6, small, false).empty());  // exactly 1e5 frames after the first
  CaseSize huge;
  huge.other_frame_values = 9e7;  // 720 MB per frame (1e7 rod nodes)
  CHECK_THAT(refusal(run_of(1.0, 1e-3), 1e-4, huge, false), Catch::Contains("a result file of about"));
  CHECK(refusal(run_of(1.0, 1e-3), 1e-4, huge, true).empty());
}

TEST_CASE("the clock's resolution and a run of at least 10 steps are never lifted", "[io][limits]") {
  CHECK_THAT(refusal(run_of(1.0, 0.1), 1e-14, {}, true), Catch::Contains("2^40"));
  CHECK_THAT(refusal(run_of(1.0, 0.1), 0.2, {}, true), Catch::Contains("fewer than 10 steps"));
  CHECK_THAT(refusal(run_of(1.0, 0.1), 1e-300, {}, true), Catch::Contains("below the smallest step"));
}

TEST_CASE("memory estimates above the machine's memory are refused", "[io][limits]") {
  CHECK(machine_memory() > 1e8);
  CHECK_NOTHROW(check_memory(grain_case_size(1000), "c.json", "/rods/0/elements", "x"));
  CHECK_THROWS_AS(check_memory(grain_case_size(1000000000000), "c.json", "/rods/0/elements", "x"), CaseError);
}

TEST_CASE("a result file is locked against a second writer", "[io][lock]") {
  const std::string path = (std::filesystem::temp_directory_path() / "lock_test.h5").string();
  {
    FileLock first(path);
    CHECK(std::filesystem::exists(path + ".lock"));
    CHECK_THROWS_WITH(FileLock(path), Catch::Contains("is being written by another run"));
  }
  CHECK_FALSE(std::filesystem::exists(path + ".lock"));
  CHECK_NOTHROW(FileLock(path));
}

TEST_CASE("a result file appears under its name only once its layout is on disk", "[io][lock]") {
  const std::string path = (std::filesystem::temp_directory_path() / "partial_test.h5").string();
  std::remove(path.c_str());
  {
    ResultFile file(path);
    file.set_attribute("case", "{}");
    CHECK_FALSE(std::filesystem::exists(path));
    CHECK(std::filesystem::exists(path + ".partial"));
    file.begin_frames();
    CHECK(std::filesystem::exists(path));
    CHECK_FALSE(std::filesystem::exists(path + ".partial"));
    CHECK_FALSE(file.replaced());
    file.finish(0.0, 0, "completed");
  }
  {
    ResultFile again(path);
    again.begin_frames();
    CHECK(again.replaced());
  }
  {
    ResultFile abandoned(path);  // destroyed before begin_frames: the earlier file stays
  }
  CHECK(std::filesystem::exists(path));
  CHECK_FALSE(std::filesystem::exists(path + ".partial"));
  std::filesystem::remove(path);
  std::filesystem::remove(std::filesystem::path(path).replace_extension(".xmf"));
}

TEST_CASE("a key repeated in one object is refused with its pointer", "[io]") {
  CHECK_THROWS_WITH(Document::from_text(R"({"a": [{"b": 1}, {"c": {"d": 1, "d": 2}}]})", "t.json"),
                    Catch::StartsWith("t.json: /a/1/c/d: duplicate key \"d\""));
  CHECK_NOTHROW(Document::from_text(R"({"a": {"d": 1}, "b": {"d": 2}, "c": [{"d": 1}, {"d": 2}]})", "t.json"));
}

TEST_CASE("automatic checkpoints: runs of one case to different ends share their times", "[io][limits]") {
  // end / 10 rounded to a power of ten: the sieve's 5, 10 and 20 s runs all checkpoint every second
  for (double end : {5.0, 10.0, 20.0}) CHECK(io::auto_checkpoint_interval(end, 1e-3) == Approx(1.0).epsilon(1e-12));
  CHECK(io::auto_checkpoint_interval(50.0, 1e-3) == Approx(10.0).epsilon(1e-12));
  CHECK(io::auto_checkpoint_interval(0.05, 1e-7) == Approx(0.01).epsilon(1e-12));  // 6.1: 5 checkpoints
  CHECK(io::auto_checkpoint_interval(0.05, 1e-6) == Approx(0.01).epsilon(1e-12));
  CHECK(io::auto_checkpoint_interval(2.0, 1e-2) == Approx(10.0).epsilon(1e-12));  // at least 1000 steps
}
