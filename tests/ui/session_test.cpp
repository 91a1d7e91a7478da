// The window's session without a window: opening in the background, hiding, selecting,
// re-thresholding, another tree, refining to N passes, a failed open that keeps the session.
#include "ui/session.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <set>
#include <thread>

#include "render/output/output.h"
#include "render/scene/scene_edit.h"
#include "tests/support/session_loop.h"
#include "tests/support/temp_folder.h"

using namespace topovol;

namespace {

const std::string kDefaultScene = std::string(TOPOVOL_SOURCE_DIR) + "/scenes/default.json";

void openDefault(Session& s) { test::openAndWait(s, kDefaultScene); }

std::set<uint32_t> hiddenIn(const Scene& scene) { return {scene.hidden.begin(), scene.hidden.end()}; }

}  // namespace

TEST_CASE("a scene opens in the background with its segments, histograms and image size", "[ui]") {
  Session s({});
  CHECK_FALSE(s.loaded());
  openDefault(s);
  CHECK(s.sceneVersion == 1);
  CHECK(s.segmentCount() >= 3);
  CHECK(s.histograms.size() == s.segmentCount() * kHistogramBins);
  CHECK(s.scene.render.width == 48);
  CHECK(s.scene.camera.has_value());
  CHECK(s.sessionPath == "default.session.json");  // in the working folder, not beside the scene
  CHECK(s.imagePath == "default.view.png");
  CHECK_FALSE(s.failed);
}

TEST_CASE("a selection shows only the selected segments, and ctrl-click adds and takes out", "[ui]") {
  Session s({});
  openDefault(s);
  const std::set<uint32_t> hiddenBefore = hiddenIn(s.scene);
  s.select(1, false);
  std::set<uint32_t> others;
  for (uint32_t id = 0; id < s.segmentCount(); ++id)
    if (id != 1) others.insert(id);
  CHECK(hiddenIn(s.shownScene()) == others);
  CHECK(hiddenIn(s.scene) == hiddenBefore);  // the scene itself is not changed
  s.select(2, true);
  CHECK(s.selection == std::vector<uint32_t>{1, 2});
  s.select(2, true);
  CHECK(s.selection == std::vector<uint32_t>{1});
  s.select(2, false);
  CHECK(s.selection == std::vector<uint32_t>{2});
  s.clearSelection();
  CHECK(hiddenIn(s.shownScene()) == hiddenBefore);
}

TEST_CASE("hiding and showing edit the scene's hidden list once per segment", "[ui]") {
  Session s({});
  openDefault(s);
  s.setHidden(2, true);
  s.setHidden(2, true);
  CHECK(std::count(s.scene.hidden.begin(), s.scene.hidden.end(), 2u) == 1);
  s.setHidden(2, false);
  CHECK(std::count(s.scene.hidden.begin(), s.scene.hidden.end(), 2u) == 0);
}

TEST_CASE("a new threshold re-segments in the background, and the latest asked for wins", "[ui]") {
  Session s({});
  openDefault(s);
  s.setHidden(uint32_t(s.segmentCount() - 1), true);
  s.select(0, false);
  s.setThreshold(0.9);
  s.setThreshold(1.0);  // while the first runs: the latest wins
  test::waitFor(s, [&] { return !s.busy(); });
  CHECK(s.scene.persistence == 1.0);
  CHECK(s.segmentCount() == 1);  // above the range one segment is left
  CHECK(s.segmentationVersion >= 2);
  auto gone = [&](uint32_t id) { return id >= 1; };  // what is carried names today's segments only
  CHECK(std::none_of(s.selection.begin(), s.selection.end(), gone));
  CHECK(std::none_of(s.scene.hidden.begin(), s.scene.hidden.end(), gone));
  for (const SegmentGroup& g : s.scene.groups) CHECK(std::none_of(g.segments.begin(), g.segments.end(), gone));
}

TEST_CASE("another tree is computed in the background and replaces the shown one", "[ui]") {
  Session s({});
  openDefault(s);
  const uint64_t topologies = s.topologyVersion;
  s.setTree(TreeType::Join, s.scene.mesh);
  CHECK(s.treeSeconds() >= 0);
  test::waitFor(s, [&] { return !s.busy(); });
  CHECK(s.data.topology.type == TreeType::Join);
  CHECK(s.topologyVersion == topologies + 1);
  CHECK(s.segmentCount() == s.segmentation->segments.size());
}

TEST_CASE("waiting for N passes ends with an image of exactly N passes", "[ui]") {
  Session s({});
  openDefault(s);
  test::waitFor(s, [&] { return s.waitPasses(2); });
  CHECK(s.frame().passes == 2);
  CHECK(s.frame().image.width == 48);
  s.setHidden(1, true);
  CHECK_FALSE(s.waitPasses(2));  // the image shown is of the scene before
  test::waitFor(s, [&] { return s.waitPasses(2); });
}

TEST_CASE("a file that fails to open is reported and the open session stays", "[ui]") {
  Session s({});
  openDefault(s);
  const size_t segments = s.segmentCount();
  s.open("/no/such/scene.json");
  test::waitFor(s, [&] { return !s.busy(); });
  CHECK(s.failed);
  CHECK_THAT(s.loadError, Catch::Contains("/no/such/scene.json"));
  CHECK(s.loaded());
  CHECK(s.segmentCount() == segments);
  CHECK(s.sceneVersion == 1);
}

TEST_CASE("the histogram counts the selection, or the edited function's segments", "[ui]") {
  Session s({});
  openDefault(s);
  const std::vector<float>& all = s.histogram();
  REQUIRE(all.size() == size_t(kHistogramBins));
  CHECK(*std::max_element(all.begin(), all.end()) == 1.0f);
  CHECK(s.histogramSegmentCount() == segmentsOfGroup(s.scene, GroupId(), s.segmentCount()).size());
  s.select(1, false);
  const std::vector<float> one = s.histogram();
  CHECK(s.histogramSegmentCount() == 1);
  for (float x : one) CHECK((x >= 0 && x <= 1));
  s.editing = GroupId::group(0);  // the default scene's first group, "cavity"
  s.clearSelection();
  s.histogram();
  CHECK(s.histogramSegmentCount() == s.scene.groups[0].segments.size());
}

TEST_CASE("the editor follows the selection to its group's transfer function", "[ui]") {
  Session s({});
  openDefault(s);
  REQUIRE(!s.scene.groups.empty());
  const uint32_t grouped = s.scene.groups[0].segments.at(0);
  s.select(grouped, false);
  CHECK(s.editing == GroupId::group(0));
  CHECK(&s.editedTransferFunction() == &s.scene.groups[0].transferFunction);
  const std::vector<uint32_t> free = segmentsOfGroup(s.scene, GroupId(), s.segmentCount());
  REQUIRE(!free.empty());
  s.select(free[0], false);
  CHECK(s.editing.isDefault());
}

TEST_CASE("asking for about N segments re-simplifies to the nearest count there is", "[ui]") {
  Session s({std::string(TOPOVOL_SHARED_DIR) + "/data"});
  test::openAndWait(s, std::string(TOPOVOL_SOURCE_DIR) + "/scenes/nucleon.json");
  std::vector<size_t> counts;
  for (size_t n : {1, 3, 8}) {
    s.setSegmentCount(n);
    test::waitFor(s, [&] { return !s.busy(); });
    CHECK(s.segmentCount() == segmentCountAt(s.data.topology, thresholdForSegmentCount(s.data.topology, n)));
    counts.push_back(s.segmentCount());
  }
  CHECK(counts[0] < counts[1]);
  CHECK(counts[1] < counts[2]);
}

TEST_CASE("a click on the image selects the segment seen there, and on the background it clears", "[ui]") {
  Session s({});
  openDefault(s);
  const Image before = test::imageAfter(s, 1);
  // The brightest pixel: some segment is seen there.
  size_t brightest = 0;
  for (size_t p = 0; p < before.rgb.size(); p += 3)
    if (before.rgb[p] + before.rgb[p + 1] + before.rgb[p + 2] >
        before.rgb[brightest] + before.rgb[brightest + 1] + before.rgb[brightest + 2])
      brightest = p;
  const int x = int(brightest / 3) % before.width, y = int(brightest / 3) / before.width;
  REQUIRE(s.pickAt(x + 0.5, y + 0.5, false));
  REQUIRE(s.selection.size() == 1);
  const uint32_t picked = s.selection.front();
  CHECK_THAT(s.message, Catch::Contains("picked segment " + std::to_string(picked)));
  // The pick is what is seen there: shown alone it still lights the pixel, hidden it changes it.
  const Image alone = test::imageAfter(s, 1);
  CHECK(alone.pixel(x, y)[0] + alone.pixel(x, y)[1] + alone.pixel(x, y)[2] > 0);
  s.clearSelection();
  s.setHidden(picked, true);
  const Image without = test::imageAfter(s, 1);
  CHECK(without.pixel(x, y)[0] + without.pixel(x, y)[1] + without.pixel(x, y)[2] !=
        before.pixel(x, y)[0] + before.pixel(x, y)[1] + before.pixel(x, y)[2]);
  s.setHidden(picked, false);
  // Ctrl adds; the corner sees nothing: a click there clears the selection, a ctrl-click keeps it.
  test::imageAfter(s, 1);
  REQUIRE(s.pickAt(x + 0.5, y + 0.5, true));
  CHECK(s.selection == std::vector<uint32_t>{picked});
  REQUIRE(s.pickAt(0.5, 0.5, true));
  CHECK(s.selection == std::vector<uint32_t>{picked});
  REQUIRE(s.pickAt(0.5, 0.5, false));
  CHECK(s.selection.empty());
  CHECK_THAT(s.message, Catch::Contains("nothing visible there"));
}

TEST_CASE("value histograms add the segments' counts and scale them by log(1 + count)", "[ui]") {
  std::vector<int64_t> histograms(2 * kHistogramBins, 0);
  histograms[3] = 99;                   // segment 0, bin 3
  histograms[kHistogramBins + 3] = 900;  // segment 1, bin 3
  histograms[kHistogramBins + 7] = 9;    // segment 1, bin 7
  const std::vector<float> one = logHistogram(histograms, {1});
  CHECK(one[3] == 1.0f);
  CHECK(one[7] == Approx(std::log(10.0) / std::log(901.0)));
  CHECK(one[0] == 0);
  const std::vector<float> both = logHistogram(histograms, {0, 1});
  CHECK(both[3] == 1.0f);
  CHECK(both[7] == Approx(std::log(10.0) / std::log(1000.0)));
  CHECK(logHistogram(histograms, {}) == std::vector<float>(kHistogramBins, 0.0f));
}

TEST_CASE("the sky map is set by path and lights the path-traced image, and a bad path is refused", "[ui]") {
  test::TempFolder dir("session_sky");
  Image bright(16, 8);
  std::fill(bright.rgb.begin(), bright.rgb.end(), 4.0f);
  const std::string map = dir.file("bright.exr");
  writeImage(bright, map);
  Session s({});
  openDefault(s);
  s.setMode(true);
  s.scene.render.path.sun = {0, 0, 0};
  s.changed();
  const Image gradient = test::imageAfter(s, 2);
  s.setSkyMap(map);
  CHECK(s.scene.render.path.skyMap == map);
  const Image mapped = test::imageAfter(s, 2);
  double sumGradient = 0, sumMapped = 0;
  for (size_t i = 0; i < gradient.rgb.size(); ++i) sumGradient += gradient.rgb[i], sumMapped += mapped.rgb[i];
  CHECK(sumMapped > 4 * sumGradient);  // (the gradient's brightest is 0.55)
  CHECK_THROWS_WITH(s.setSkyMap(dir.file("sky.png")), Catch::Contains("sky.png: not an .exr file"));
  CHECK_THROWS_WITH(s.setSkyMap(dir.file("none.exr")), Catch::Contains("none.exr: no such sky map"));
  CHECK(s.scene.render.path.skyMap == map);
  s.setSkyMap("");
  CHECK(s.scene.render.path.skyMap.empty());
}
