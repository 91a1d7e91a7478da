// Driving a Session as the window's loop does, for the ui tests.
#pragma once

#include <catch2/catch.hpp>

#include <chrono>
#include <string>
#include <thread>

#include "ui/session.h"

namespace topovol::test {

// Polls until `done`; fails after two minutes.
template <class Done> void waitFor(Session& s, Done done) {
  const auto until = Session::Clock::now() + std::chrono::minutes(2);
  for (;;) {
    s.poll();
    s.takeFrame();
    if (done()) return;
    REQUIRE(Session::Clock::now() < until);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// Opens a scene or volume file at a small image size and waits until it is open.
inline void openAndWait(Session& s, const std::string& path, int width = 48, int height = 40) {
  s.imageSize = {width, height};
  s.open(path);
  waitFor(s, [&] { return !s.busy(); });
  REQUIRE(s.loaded());
}

// The image of exactly `passes` passes of the scene as it is now.
inline Image imageAfter(Session& s, int passes) {
  waitFor(s, [&] { return !s.busy() && s.waitPasses(passes); });
  return s.frame().image;
}

}  // namespace topovol::test
