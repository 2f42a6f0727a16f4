#include "rstep/core/planning/walking_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "rstep/core/common/validation.hpp"

namespace rstep {

namespace {

int framesOf(double duration, double dt) noexcept {
  return static_cast<int>(std::lround(duration / dt));
}

/// The shared checks with the "walking." prefix of this part's names.
std::optional<Error> inRange(const char* name, double value, double lo, double hi,
                             const char* unit) {
  return checkInRange(std::string("walking.") + name, value, lo, hi, unit);
}

}  // namespace

int WalkingParameters::stepFrames() const noexcept { return framesOf(step_duration, frame_period); }
int WalkingParameters::doubleSupportFrames() const noexcept {
  return static_cast<int>(std::lround(double_support_ratio * stepFrames()));
}
int WalkingParameters::startFrames() const noexcept {
  return framesOf(start_duration, frame_period);
}
int WalkingParameters::stopFrames() const noexcept { return framesOf(stop_duration, frame_period); }

std::optional<Error> validate(const WalkingParameters& p) {
  // The foot outline first: other fields' bounds follow it.
  if (auto e = inRange("foot.front", p.foot.front, 1e-3, 0.5, "m")) return e;
  if (auto e = inRange("foot.back", p.foot.back, 1e-3, 0.5, "m")) return e;
  if (auto e = inRange("foot.inner", p.foot.inner, 1e-3, 0.5, "m")) return e;
  if (auto e = inRange("foot.outer", p.foot.outer, 1e-3, 0.5, "m")) return e;
  if (auto e = checkDeclared(p, "walking")) return e;
  if (p.stepFrames() < 3) {
    return Error{"walking.step_duration", formatValue(p.step_duration),
                 "must last at least 3 frames (>= " + formatValue(2.5 * p.frame_period) + " s)"};
  }
  if (p.doubleSupportFrames() < 1 || p.singleSupportFrames() < 2) {
    return Error{"walking.double_support_ratio", formatValue(p.double_support_ratio),
                 "must be in (0, 1) with at least 1 frame of double support and 2 of single "
                 "support (" +
                     std::to_string(p.stepFrames()) + " frames per step)"};
  }
  return std::nullopt;
}

}  // namespace rstep
