// The persistence curve counts pairs at or above each threshold.
#include <catch2/catch.hpp>

#include "topology/persistence.h"

using namespace topovol;

TEST_CASE("persistence curve steps at each distinct persistence", "[topology]") {
  std::vector<PersistencePair> pairs;
  for (double d : {1.0, 3.0, 3.0, 7.0}) pairs.push_back({0, 1, 0.0, d, PairType::MinSaddle});
  const auto curve = persistenceCurve(pairs);
  REQUIRE(curve.size() == 3);
  CHECK(curve[0].threshold == 1.0);
  CHECK(curve[0].pairCount == 4);
  CHECK(curve[1].threshold == 3.0);
  CHECK(curve[1].pairCount == 3);
  CHECK(curve[2].threshold == 7.0);
  CHECK(curve[2].pairCount == 1);
  CHECK(persistenceCurve({}).empty());
}
