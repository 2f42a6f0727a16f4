// Off-screen video of a NaoSimulation: MuJoCo renders into an off-screen buffer of a hidden
// GLFW window, mjr_readPixels reads each frame, ffmpeg (a child process fed through a pipe)
// encodes them as H.264 MP4.
//
// It needs an X display (OpenGL context). On a machine without one, run the program under
// Xvfb: `xvfb-run -a <program> ...` (Debian packages xvfb, xauth, libglfw3-dev, ffmpeg).
// Without a display create() fails with an Error saying so; it never falls back silently.
// The simulation must outlive the recorder and stay where it is (the recorder keeps a pointer);
// render from one thread (GLFW).
#pragma once

#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>

#include "rstep/core/common/expected.hpp"
#include "rstep/mujoco/simulation.hpp"

namespace rstep::mujoco {

/// docs/simulation.md has the table.
struct VideoOptions {
  int width = 640;         ///< [px], even
  int height = 480;        ///< [px], even
  double fps = 25;         ///< frames per simulated second
  double distance = 1.3;   ///< camera distance from the torso [m]
  double azimuth = 135.0;  ///< camera azimuth [deg] (MuJoCo's convention)
  double elevation = -15;  ///< camera elevation [deg]
};

/// The declaration of the options; the sizes must be even besides (H.264).
template <class V>
void visit(VideoOptions& o, V& v) {
  v.integer({"width", "px", Range::closed(16, 1920), "image width, even"}, o.width);
  v.integer({"height", "px", Range::closed(16, 1080), "image height, even"}, o.height);
  v.number({"fps", "1/s", Range::closed(1, 100), "frames per simulated second"}, o.fps);
  v.number({"distance", "m", Range::leftOpen(0, 10), "camera distance from the torso"}, o.distance);
  v.number({"azimuth", "deg", Range::closed(-360, 360), "camera azimuth (MuJoCo's convention)"},
           o.azimuth);
  v.number({"elevation", "deg", Range::closed(-90, 90), "camera elevation"}, o.elevation);
}

std::optional<Error> validate(const VideoOptions& options);

class VideoRecorder {
 public:
  /// Opens the OpenGL context and starts ffmpeg writing `path`. Errors: "mujoco.video.display"
  /// (no X display or no OpenGL context), "mujoco.video.ffmpeg" (not found or could not
  /// start), an option ("mujoco.video.width", ...).
  [[nodiscard]] static Expected<VideoRecorder> create(const NaoSimulation& sim,
                                                      const std::filesystem::path& path,
                                                      const VideoOptions& options = {});

  VideoRecorder(VideoRecorder&&) noexcept;
  VideoRecorder& operator=(VideoRecorder&&) noexcept;
  /// finish() if not done yet (its error is then lost).
  ~VideoRecorder();

  /// Renders the frames that are due at the simulation's current time (one every 1/fps s of
  /// simulated time, from time 0; a frame due twice is written twice). Call after each step.
  std::optional<Error> capture();
  /// Closes the pipe and waits for ffmpeg: Error "mujoco.video.ffmpeg" if it failed.
  std::optional<Error> finish();
  [[nodiscard]] int frames() const noexcept;

 private:
  struct Impl;
  explicit VideoRecorder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace rstep::mujoco
