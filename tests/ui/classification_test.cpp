// Groups, hidden segments and the selection belong to features, not ids: carried by voxel overlap
// across a change of tree or threshold, so that a round trip gives back the same image; undo and
// redo of every edit.
#include "ui/classification.h"

#include <catch2/catch.hpp>

#include "render/scene/scene_edit.h"
#include "tests/support/session_loop.h"
#include "ui/session.h"

using namespace topovol;
using topovol::test::imageAfter;
using topovol::test::openAndWait;
using topovol::test::waitFor;

namespace {

const std::string kScenes = std::string(TOPOVOL_SOURCE_DIR) + "/scenes/";
const std::string kData = std::string(TOPOVOL_SHARED_DIR) + "/data/";

int64_t voxelsOf(const Session& s, const std::vector<uint32_t>& ids) {
  int64_t n = 0;
  for (uint32_t id : ids) n += s.segmentation->segments[id].stats.voxelCount;
  return n;
}

void setTree(Session& s, TreeType type) {
  s.setTree(type, s.scene.mesh);
  waitFor(s, [&] { return !s.busy(); });
  REQUIRE(s.data.topology.type == type);
}

void setThreshold(Session& s, double fraction) {
  s.setThreshold(fraction);
  waitFor(s, [&] { return !s.busy(); });
}

// The lists of a classification, which name segment ids.
auto lists(const Classification& c) {
  std::vector<std::vector<uint32_t>> out{c.hidden, c.selection};
  for (const SegmentGroup& g : c.groups) out.push_back(g.segments);
  return out;
}

}  // namespace

TEST_CASE("nucleon: contour -> split -> contour gives back the groups and the image bit for bit", "[ui]") {
  Session s({kData});
  openAndWait(s, kScenes + "nucleon.json");
  const Classification before = s.classification();
  const Image image = imageAfter(s, 2);
  setTree(s, TreeType::Split);
  // Its split tree at 0.1 is one segment, mostly the hidden air: no group can be kept, and the
  // window says so.
  REQUIRE(s.segmentCount() == 1);
  CHECK_THAT(s.message, Catch::Contains("group 'inner minima' lost its segments"));
  setTree(s, TreeType::Contour);
  CHECK(lists(s.classification()) == lists(before));
  CHECK(imageAfter(s, 2).rgb == image.rgb);
}

TEST_CASE("fuel: a group of peaks survives 0.1 -> 0.02 -> 0.1", "[ui]") {
  Session s({kData});
  openAndWait(s, kData + "fuel_64x64x64_uint8.raw");
  setThreshold(s, 0.1);
  std::vector<uint32_t> peaks;
  for (uint32_t id = 0; id < s.segmentCount(); ++id)
    if (s.segmentation->segments[id].upperType == NodeType::Maximum &&
        s.segmentation->segments[id].lowerType != NodeType::Minimum)
      peaks.push_back(id);
  REQUIRE(peaks.size() >= 2);
  const GroupId group = addGroup(s.scene, "peaks");
  assignSegments(s.scene, group, peaks);
  s.scene.groups[group.index()].transferFunction.opacity = {{0, 0.5}};
  s.changed();
  const int64_t peakVoxels = voxelsOf(s, peaks);
  const Classification before = s.classification();
  const Image image = imageAfter(s, 2);

  setThreshold(s, 0.02);
  REQUIRE(s.segmentCount() > before.on->segments.size());
  const std::vector<uint32_t>& finer = s.scene.groups[group.index()].segments;
  CHECK(finer.size() >= peaks.size());
  // The finer segments carried hold nearly the same voxels (each joins by majority).
  CHECK(double(voxelsOf(s, finer)) == Approx(double(peakVoxels)).epsilon(0.2));

  setThreshold(s, 0.1);
  CHECK(lists(s.classification()) == lists(before));
  CHECK(imageAfter(s, 2).rgb == image.rgb);
}

TEST_CASE("neghip: the peaks group is kept from join to contour and what is lost is said", "[ui]") {
  Session s({kData});
  openAndWait(s, kScenes + "neghip.json");
  REQUIRE(s.scene.groups.at(0).segments == std::vector<uint32_t>{6});
  setTree(s, TreeType::Contour);
  CHECK_FALSE(s.scene.groups[0].segments.empty());
  // A threshold that leaves one segment cannot keep the group: the window says so.
  setThreshold(s, 1.0);
  CHECK(s.scene.groups[0].segments.empty());
  CHECK_THAT(s.message, Catch::Contains("group 'peaks' lost its segments"));
}

TEST_CASE("undo and redo step through every edit, a drag being one step", "[ui]") {
  Session s({kData});
  openAndWait(s, kScenes + "default.json");
  const Classification opened = s.classification();
  CHECK_FALSE(s.undo());  // nothing to undo yet

  s.setHidden(1, true);
  const GroupId group = addGroup(s.scene, "g");
  s.editing = group;
  assignSegments(s.scene, group, {2});
  s.changed();
  const Classification assigned = s.classification();
  s.gesture = true;  // a drag of an opacity point: three frames, one step
  for (double a : {0.1, 0.2, 0.3}) {
    s.editedTransferFunction().opacity.back().opacity = a;
    s.changed();
  }
  s.gesture = false;
  s.changed();  // the drag ended; nothing else changed: no step
  const Classification dragged = s.classification();
  CHECK(s.history().undoable() == 3);

  REQUIRE(s.undo());
  CHECK(s.classification() == assigned);
  REQUIRE(s.undo());
  CHECK(s.scene.groups == opened.groups);  // the group was made and given segment 2 in one step
  CHECK(s.scene.hidden == std::vector<uint32_t>{0, 1});
  REQUIRE(s.undo());
  CHECK(s.classification() == opened);
  CHECK_FALSE(s.undo());
  REQUIRE(s.redo());
  REQUIRE(s.redo());
  REQUIRE(s.redo());
  CHECK(s.classification() == dragged);
  CHECK_FALSE(s.redo());
  s.undo();
  s.setHidden(3, true);  // a new edit drops what could be redone
  CHECK(s.history().redoable() == 0);
  REQUIRE(s.undo());
  CHECK(s.classification() == assigned);
  CHECK(s.redo());
}

TEST_CASE("an undo after a change of threshold is carried to today's segments", "[ui]") {
  Session s({kData});
  openAndWait(s, kScenes + "nucleon.json");
  const Classification opened = s.classification();
  s.setHidden(3, true);
  setThreshold(s, 0.02);
  REQUIRE(s.segmentCount() > opened.on->segments.size());
  REQUIRE(s.undo());  // to the scene as opened, on the 0.02 segments
  CHECK(s.classification().on == s.segmentation);
  setThreshold(s, 0.1);
  CHECK(lists(s.classification()) == lists(opened));
}

TEST_CASE("carrying onto the same segmentation changes nothing, and a carry counts what it cannot keep", "[ui]") {
  Session s({kData});
  openAndWait(s, kScenes + "nucleon.json");
  const Classification c = s.classification();
  CarryReport report;
  CHECK(carry(c, c.on, &report) == c);
  CHECK(report.text().empty());
}
