// Progress reports: what a reporter reads of a stage, and pausing.
#include "topology/base/progress.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace topovol;

TEST_CASE("a snapshot and its line say the stage and how much of it is done", "[base]") {
  Progress p;
  p.begin("join and split sweeps", 200);
  p.advance(90);
  const Progress::Snapshot s = p.snapshot();
  CHECK(s.stage == "join and split sweeps");
  CHECK(s.done == 90);
  CHECK(s.total == 200);
  CHECK(progressText(s).find("join and split sweeps   45 %") == 0);
  p.begin("rendering", 16, "passes");
  p.advance(7);
  CHECK(progressText(p.snapshot()).find("rendering  7/16 passes") == 0);
  p.begin("sorting the values");
  CHECK(progressText(p.snapshot()).find("sorting the values  ") == 0);
  CHECK(progressText(p.snapshot()).find('%') == std::string::npos);
}

TEST_CASE("the stage listener hears each stage's name before it begins", "[base]") {
  Progress p;
  std::vector<std::string> heard;
  p.setStageListener([&](const std::string& stage) {
    heard.push_back(stage + " after " + p.snapshot().stage);
  });
  p.begin("sorting");
  p.begin("sweeping", 10);
  CHECK(heard == std::vector<std::string>{"sorting after ", "sweeping after sorting"});
}

TEST_CASE("pause clears the stage and calls the listener before returning", "[base]") {
  Progress p;
  int calls = 0;
  p.setPauseListener([&] { ++calls; });
  p.begin("segmenting");
  p.pause();
  CHECK(calls == 1);
  CHECK(p.snapshot().stage.empty());
}
