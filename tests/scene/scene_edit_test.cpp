// The edits the window's transfer-function panel and the viewer's script make: each leaves a
// scene that validates, saves and loads back.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <filesystem>

#include "render/scene/scene_edit.h"
#include "render/scene/scene_segments.h"

using namespace topovol;

namespace {

TransferFunction threePoints() {
  TransferFunction tf = rampTransferFunction(0, 100);
  REQUIRE(tf.opacity.size() == 3);
  return tf;
}

}  // namespace

TEST_CASE("opacity points stay sorted and in range whatever the edit", "[scene]") {
  TransferFunction tf = threePoints();
  CHECK(addOpacityPoint(tf, 50, 2.0) == 2);  // between 10 and 100, clamped to 1
  CHECK(tf.opacity[2].opacity == 1.0);
  CHECK(addOpacityPoint(tf, -5, -1) == 0);
  CHECK(tf.opacity[0].opacity == 0.0);
  const size_t last = addOpacityPoint(tf, 1e9, 0.5);
  CHECK(last == tf.opacity.size() - 1);
  CHECK(validateTransferFunction(tf).empty());

  moveOpacityPoint(tf, 2, 1e6, 0.3);  // cannot pass its right neighbour
  CHECK(tf.opacity[2].value == tf.opacity[3].value);
  moveOpacityPoint(tf, 2, -1e6, 0.3);  // nor its left one
  CHECK(tf.opacity[2].value == tf.opacity[1].value);
  moveOpacityPoint(tf, 99, 0, 0);  // no such point: nothing happens
  CHECK(validateTransferFunction(tf).empty());

  while (tf.opacity.size() > 1) REQUIRE(removeOpacityPoint(tf, 0));
  CHECK_FALSE(removeOpacityPoint(tf, 0));  // the last point stays
  CHECK_FALSE(removeOpacityPoint(tf, 5));
  CHECK(validateTransferFunction(tf).empty());
}

TEST_CASE("colour maps are replaced by name over the range", "[scene]") {
  TransferFunction tf = threePoints();
  REQUIRE(setColorMap(tf, "cool-warm", -1, 1));
  CHECK(tf.colorMapName == "cool-warm");
  CHECK(tf.color.front().value == -1);
  CHECK(tf.color.back().value == 1);
  CHECK_FALSE(setColorMap(tf, "rainbow", 0, 1));
  CHECK(tf.colorMapName == "cool-warm");  // unchanged
}

TEST_CASE("a ramp fits any value range, a constant one included", "[scene]") {
  for (auto [lo, hi] : {std::pair{0.0, 255.0}, std::pair{-3.4e38, 3.4e38}, std::pair{7.0, 7.0}}) {
    const TransferFunction tf = rampTransferFunction(lo, hi);
    CHECK(validateTransferFunction(tf).empty());
    CHECK(evaluate(tf, hi).alpha > 0);
  }
}

TEST_CASE("assigning segments moves them between groups, never into two", "[scene]") {
  Scene s;
  s.file = "edited.json";
  s.defaultTransferFunction = threePoints();
  const GroupId a = addGroup(s, "a"), b = addGroup(s, "b");
  CHECK(a == GroupId::group(0));
  CHECK(!a.isDefault());
  CHECK(GroupId().isDefault());
  CHECK(s.groups[a.index()].transferFunction.opacity.size() == 3);  // a copy of the default
  assignSegments(s, a, {1, 2, 2, 3});
  CHECK(s.groups[a.index()].segments == std::vector<uint32_t>{1, 2, 3});
  assignSegments(s, b, {2});
  CHECK(s.groups[a.index()].segments == std::vector<uint32_t>{1, 3});
  CHECK(s.groups[b.index()].segments == std::vector<uint32_t>{2});
  assignSegments(s, GroupId(), {3});  // back to the default
  CHECK(s.groups[a.index()].segments == std::vector<uint32_t>{1});
  CHECK(segmentsOfGroup(s, GroupId(), 5) == std::vector<uint32_t>{0, 3, 4});
  CHECK(segmentsOfGroup(s, b, 5) == std::vector<uint32_t>{2});
  CHECK_NOTHROW(segmentGroups(s, 5));  // what the renderer checks

  // The edited scene saves and loads back.
  s.volume.recipe = GenerateRecipe{};
  s.render.boundary = RenderSettings::Boundary::Exact;
  const std::string path =
      (std::filesystem::temp_directory_path() / ("topovol_edit_" + std::to_string(::getpid()) + ".json")).string();
  saveScene(s, path);
  const Scene back = loadScene(path);
  std::filesystem::remove(path);
  REQUIRE(back.groups.size() == 2);
  CHECK(back.groups[1].segments == std::vector<uint32_t>{2});
  CHECK(back.groups[0].transferFunction.colorMapName == "viridis");
  CHECK(back.render.boundary == RenderSettings::Boundary::Exact);
}

TEST_CASE("the boundary rule is voxel or exact, nothing else", "[scene]") {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("topovol_rule_" + std::to_string(::getpid()) + ".json")).string();
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(R"({"volume": {"generate": {"name": "phantom", "dims": [8, 8, 8]}},
      "transfer_function": {"opacity": [[0, 0], [255, 1]], "color": "viridis"}, "render": {"boundary": "smooth"}})",
               f);
    std::fclose(f);
  }
  CHECK_THROWS_WITH(loadScene(path),
                    Catch::Contains(path) && Catch::Contains("render.boundary") && Catch::Contains("smooth"));
  std::filesystem::remove(path);
}

TEST_CASE("a volume file alone makes a scene, and a missing one is named", "[scene]") {
  CHECK_THROWS_WITH(volumeScene("/no/such/volume_8x8x8_uint8.raw"), Catch::Contains("/no/such/volume_8x8x8_uint8.raw"));
  const std::string path =
      (std::filesystem::temp_directory_path() / ("topovol_vol_" + std::to_string(::getpid()) + "_2x2x2_uint8.raw"))
          .string();
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fwrite("\0\1\2\3\4\5\6\7", 1, 8, f);
    std::fclose(f);
  }
  const Scene s = volumeScene(path);
  std::filesystem::remove(path);
  CHECK(s.volume.path == path);
  CHECK(s.suggestedPersistence);  // completeScene takes the suggested threshold, relative
  CHECK(s.defaultTransferFunction.opacity.empty());  // fitted once the values are known
}
