#include "rstep/mujoco/video.hpp"

#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace rstep::mujoco {
namespace {

/// GLFW is initialised once per process for all recorders and terminated with the last one.
int glfw_users = 0;

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string glfwMessage() {
  const char* description = nullptr;
  glfwGetError(&description);
  return description != nullptr ? description : "no reason given";
}

}  // namespace

std::optional<Error> validate(const VideoOptions& o) {
  if (auto e = checkDeclared(o, "mujoco.video")) return e;
  for (const auto& [name, size] : {std::pair{"width", o.width}, std::pair{"height", o.height}}) {
    if (size % 2 != 0) {
      return Error{std::string("mujoco.video.") + name, std::to_string(size),
                   "must be even (px; H.264 needs it)"};
    }
  }
  return std::nullopt;
}

struct VideoRecorder::Impl {
  const NaoSimulation* sim = nullptr;
  VideoOptions options;
  std::filesystem::path path;
  GLFWwindow* window = nullptr;
  mjvScene scene{};
  mjvCamera camera{};
  mjvOption option{};
  mjrContext context{};
  bool have_scene = false;
  FILE* ffmpeg = nullptr;
  std::vector<unsigned char> rgb;
  int frames = 0;
  double next_time = 0;

  ~Impl() {
    if (ffmpeg != nullptr) pclose(ffmpeg);
    if (window != nullptr) {
      glfwMakeContextCurrent(window);
      if (have_scene) {
        mjr_freeContext(&context);
        mjv_freeScene(&scene);
      }
      glfwDestroyWindow(window);
      if (--glfw_users == 0) glfwTerminate();
    }
  }
};

VideoRecorder::VideoRecorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VideoRecorder::VideoRecorder(VideoRecorder&&) noexcept = default;
VideoRecorder& VideoRecorder::operator=(VideoRecorder&&) noexcept = default;
VideoRecorder::~VideoRecorder() {
  if (impl_) finish();
}

Expected<VideoRecorder> VideoRecorder::create(const NaoSimulation& sim,
                                              const std::filesystem::path& path,
                                              const VideoOptions& options) {
  if (auto e = validate(options)) return *e;
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    return Error{"mujoco.video.display", "DISPLAY unset",
                 "rendering needs an X display: run under Xvfb, e.g. `xvfb-run -a <command>`"};
  }
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) {
    return Error{"mujoco.video.ffmpeg", "not found", "ffmpeg must be on the PATH (Debian: ffmpeg)"};
  }
  auto impl = std::make_unique<Impl>();
  impl->sim = &sim;
  impl->options = options;
  impl->path = path;
  if (glfw_users == 0 && glfwInit() != GLFW_TRUE) {
    return Error{"mujoco.video.display", std::string("DISPLAY=") + display,
                 "GLFW could not start (" + glfwMessage() + "); run under `xvfb-run -a`"};
  }
  ++glfw_users;
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  impl->window = glfwCreateWindow(options.width, options.height, "rstep", nullptr, nullptr);
  if (impl->window == nullptr) {
    if (--glfw_users == 0) glfwTerminate();
    return Error{"mujoco.video.display", std::string("DISPLAY=") + display,
                 "no OpenGL context (" + glfwMessage() + "); run under `xvfb-run -a`"};
  }
  glfwMakeContextCurrent(impl->window);
  const mjModel* m = sim.model();
  mjv_defaultCamera(&impl->camera);
  mjv_defaultOption(&impl->option);
  mjv_defaultScene(&impl->scene);
  mjr_defaultContext(&impl->context);
  mjv_makeScene(m, &impl->scene, 2000);
  mjr_makeContext(m, &impl->context, mjFONTSCALE_100);
  impl->have_scene = true;
  // Shadows and reflections cost most of a frame in software OpenGL (llvmpipe under Xvfb).
  impl->scene.flags[mjRND_SHADOW] = 0;
  impl->scene.flags[mjRND_REFLECTION] = 0;
  mjr_setBuffer(mjFB_OFFSCREEN, &impl->context);
  if (impl->context.currentBuffer != mjFB_OFFSCREEN) {
    return Error{"mujoco.video.display", std::string("DISPLAY=") + display,
                 "the OpenGL context has no off-screen buffer"};
  }
  impl->camera.type = mjCAMERA_TRACKING;
  impl->camera.trackbodyid = mj_name2id(m, mjOBJ_BODY, "torso");
  impl->camera.distance = options.distance;
  impl->camera.azimuth = options.azimuth;
  impl->camera.elevation = options.elevation;
  impl->rgb.resize(static_cast<std::size_t>(3 * options.width * options.height));

  char size[64];
  std::snprintf(size, sizeof size, "%dx%d", options.width, options.height);
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.6g", options.fps);
  // Raw RGB rows come bottom-up from OpenGL: vflip. yuv420p for players' sake.
  const std::string command =
      std::string("ffmpeg -loglevel error -y -f rawvideo -pixel_format rgb24 -video_size ") + size +
      " -framerate " + fps + " -i - -vf vflip -c:v libx264 -preset veryfast -pix_fmt yuv420p " +
      shellQuote(path.string());
  impl->ffmpeg = popen(command.c_str(), "w");
  if (impl->ffmpeg == nullptr) {
    return Error{"mujoco.video.ffmpeg", command, "could not be started"};
  }
  return VideoRecorder(std::move(impl));
}

std::optional<Error> VideoRecorder::capture() {
  Impl& v = *impl_;
  if (v.ffmpeg == nullptr)
    return Error{"mujoco.video.ffmpeg", "finished", "capture() after finish()"};
  const double now = v.sim->time();
  if (now + 1e-9 < v.next_time) return std::nullopt;
  glfwMakeContextCurrent(v.window);
  // mjv_updateScene reads the data; its non-const signature is MuJoCo's.
  mjv_updateScene(v.sim->model(), const_cast<mjData*>(v.sim->data()), &v.option, nullptr, &v.camera,
                  mjCAT_ALL, &v.scene);
  const mjrRect viewport{0, 0, v.options.width, v.options.height};
  mjr_render(viewport, &v.scene, &v.context);
  mjr_readPixels(v.rgb.data(), nullptr, viewport, &v.context);
  while (now + 1e-9 >= v.next_time) {
    if (std::fwrite(v.rgb.data(), 1, v.rgb.size(), v.ffmpeg) != v.rgb.size()) {
      return Error{"mujoco.video.ffmpeg", v.path.string(), "stopped reading frames"};
    }
    ++v.frames;
    v.next_time = v.frames / v.options.fps;
  }
  return std::nullopt;
}

std::optional<Error> VideoRecorder::finish() {
  Impl& v = *impl_;
  if (v.ffmpeg == nullptr) return std::nullopt;
  const int status = pclose(v.ffmpeg);
  v.ffmpeg = nullptr;
  if (status != 0) {
    return Error{"mujoco.video.ffmpeg", v.path.string(),
                 "ffmpeg failed (exit status " + std::to_string(status) + ")"};
  }
  return std::nullopt;
}

int VideoRecorder::frames() const noexcept { return impl_->frames; }

}  // namespace rstep::mujoco
