// Off-screen video: a few frames rendered and encoded. Needs an X display: without one, the
// test runs itself again under `xvfb-run -a` if that exists, else it is skipped.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "mujoco_test_support.hpp"
#include "rstep/mujoco/video.hpp"
#include "temp_dir.hpp"

namespace rstep::test {
namespace {

using mujoco::NaoSimulation;

bool haveDisplay() {
  const char* display = std::getenv("DISPLAY");
  return display != nullptr && *display != '\0';
}

std::string selfPath() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

TEST(MujocoVideo, WithoutADisplayTheErrorSaysToUseXvfb) {
  if (haveDisplay()) GTEST_SKIP() << "a display is present";
  NaoSimulation sim = standingSimulation();
  auto video = mujoco::VideoRecorder::create(sim, "/tmp/never-written.mp4");
  ASSERT_FALSE(video);
  EXPECT_EQ(video.error().parameter, "mujoco.video.display");
  EXPECT_NE(video.error().allowed.find("xvfb-run -a"), std::string::npos);
}

TEST(MujocoVideo, BadOptionsAreRefused) {
  mujoco::VideoOptions o;
  o.width = 641;
  auto e = mujoco::validate(o);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message(), "mujoco.video.width = 641: must be even (px; H.264 needs it)");
  o.width = 2000;
  EXPECT_EQ(mujoco::validate(o)->message(),
            "mujoco.video.width = 2000: must be an integer in 16..1920 (px)");
}

TEST(MujocoVideo, RendersAFewFramesIntoAnMp4) {
  if (!haveDisplay()) {
    if (std::getenv("RSTEP_UNDER_XVFB") != nullptr ||
        std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
      GTEST_SKIP() << "no X display and no xvfb-run";
    }
    // Mesa's driver, loaded and unloaded by the OpenGL context, leaves allocations that
    // LeakSanitizer (CI's ASan build) reports from an "<unknown module>": no leak check in
    // the rendering child (the rest of ASan stays on; the parent process is still checked).
    const char* asan = std::getenv("ASAN_OPTIONS");
    const std::string asan_options =
        std::string(asan != nullptr ? asan : "") + (asan != nullptr ? ":" : "") + "detect_leaks=0";
    const std::string command = "RSTEP_UNDER_XVFB=1 ASAN_OPTIONS=" + asan_options +
                                " xvfb-run -a " + selfPath() +
                                " --gtest_filter=MujocoVideo.RendersAFewFramesIntoAnMp4";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    return;
  }
  TempDir dir;
  const auto path = dir / "stand.mp4";
  NaoSimulation sim = standingSimulation();
  mujoco::VideoOptions o;
  o.width = 160;
  o.height = 120;
  o.fps = 25;
  auto video = mujoco::VideoRecorder::create(sim, path, o);
  ASSERT_TRUE(video) << video.error().message();
  ASSERT_FALSE(video->capture());  // t = 0
  for (int i = 0; i < 20; ++i) {
    sim.step(standingPose());
    ASSERT_FALSE(video->capture());
  }
  EXPECT_EQ(video->frames(), 6);  // t = 0, 0.04, ..., 0.2 s
  const auto finished = video->finish();
  ASSERT_FALSE(finished) << finished->message();
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_GT(std::filesystem::file_size(path), 500u);
}

}  // namespace
}  // namespace rstep::test
