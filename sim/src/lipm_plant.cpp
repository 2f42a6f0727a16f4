#include "rstep/sim/lipm_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "rstep/core/common/validation.hpp"

namespace rstep::sim {
namespace {}  // namespace

std::optional<Error> validate(const LipmPlantParameters& p) {
  if (auto e = checkPositive("plant.g", p.g, "m/s^2")) return e;
  if (auto e = checkPositive("plant.zc", p.zc, "m")) return e;
  if (auto e = checkPositive("plant.dt", p.dt, "s")) return e;
  if (auto e = checkPositive("plant.mass", p.mass, "kg")) return e;
  if (auto e = checkNonNegative("plant.com_noise_std_x", p.com_noise_std.x(), "m")) return e;
  if (auto e = checkNonNegative("plant.com_noise_std_y", p.com_noise_std.y(), "m")) return e;
  if (auto e = checkNonNegative("plant.gyro_noise_std_x", p.gyro_noise_std.x(), "rad/s")) return e;
  if (auto e = checkNonNegative("plant.gyro_noise_std_y", p.gyro_noise_std.y(), "rad/s")) return e;
  if (auto e = checkNonNegative("plant.zmp_noise_std_x", p.zmp_noise_std.x(), "m")) return e;
  if (auto e = checkNonNegative("plant.zmp_noise_std_y", p.zmp_noise_std.y(), "m")) return e;
  if (p.delay_frames < 0 || p.delay_frames > LipmPlantParameters::kMaxDelay) {
    return Error{
        "plant.delay_frames", std::to_string(p.delay_frames),
        "must be an integer in 0.." + std::to_string(LipmPlantParameters::kMaxDelay) + " (frames)"};
  }
  if (p.fall_criterion != FallCriterion::kZmp && p.fall_criterion != FallCriterion::kCapturePoint &&
      p.fall_criterion != FallCriterion::kEither) {
    return Error{"plant.fall_criterion", std::to_string(static_cast<int>(p.fall_criterion)),
                 "must be zmp, capture_point or either"};
  }
  if (auto e = checkNonNegative("plant.zmp_tolerance", p.zmp_tolerance, "m")) return e;
  if (auto e = checkNonNegative("plant.capture_margin", p.capture_margin, "m")) return e;
  if (auto e = checkNonNegative("plant.capture_time", p.capture_time, "s")) return e;
  return std::nullopt;
}

std::string_view name(FallReason reason) {
  switch (reason) {
    case FallReason::kZmpOutside:
      return "zmp_outside";
    case FallReason::kCapturePointOutside:
      return "capture_point_outside";
    case FallReason::kNone:
      break;
  }
  return "";
}

std::optional<Error> validate(const Push& push, int index) {
  std::string name = "plant.pushes[";
  name += std::to_string(index);
  name += ']';
  if (push.kind != PushKind::kVelocityChange && push.kind != PushKind::kImpulse &&
      push.kind != PushKind::kForce) {
    return Error{name + ".kind", std::to_string(static_cast<int>(push.kind)),
                 "must be velocity_change, impulse or force"};
  }
  if (auto e = checkNonNegative(name + ".time", push.time, "s")) return e;
  if (!push.value.allFinite()) {
    return Error{name + ".value", "not finite", "must be finite (m/s, N s or N by kind)"};
  }
  if (push.kind == PushKind::kForce && (!std::isfinite(push.duration) || push.duration <= 0.0)) {
    return Error{name + ".duration", formatValue(push.duration),
                 "must be finite and > 0 (s) for a force"};
  }
  return std::nullopt;
}

Expected<LipmPlant> LipmPlant::create(const LipmPlantParameters& parameters,
                                      std::span<const Push> pushes) {
  if (auto e = validate(parameters)) return *e;
  if (pushes.size() > static_cast<std::size_t>(LipmPlantParameters::kMaxPushes)) {
    return Error{"plant.pushes", std::to_string(pushes.size()) + " pushes",
                 "at most " + std::to_string(LipmPlantParameters::kMaxPushes)};
  }
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    if (auto e = validate(pushes[i], static_cast<int>(i))) return *e;
  }
  LipmPlant plant(parameters);
  for (const Push& push : pushes) plant.addPush(push);
  return plant;
}

LipmPlant::LipmPlant(const LipmPlantParameters& parameters) noexcept
    : p_(parameters), omega_(std::sqrt(parameters.g / parameters.zc)), rng_(parameters.seed) {
  reset(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
}

bool LipmPlant::addPush(const Push& push) noexcept {
  if (push_count_ >= LipmPlantParameters::kMaxPushes) return false;
  if (push.kind != PushKind::kVelocityChange && push.kind != PushKind::kImpulse &&
      push.kind != PushKind::kForce) {
    return false;
  }
  if (!std::isfinite(push.time) || push.time < time() || !push.value.allFinite()) return false;
  if (push.kind == PushKind::kForce && (!std::isfinite(push.duration) || push.duration <= 0.0)) {
    return false;
  }
  pushes_[static_cast<std::size_t>(push_count_++)] = push;
  return true;
}

void LipmPlant::reset(const Eigen::Vector2d& com_world, const Eigen::Vector2d& com_velocity_world,
                      const Eigen::Vector2d& zmp_world) noexcept {
  const bool ok = com_world.allFinite() && com_velocity_world.allFinite() && zmp_world.allFinite();
  com_ = ok ? com_world : Eigen::Vector2d::Zero();
  velocity_ = ok ? com_velocity_world : Eigen::Vector2d::Zero();
  zmp_ = ok ? zmp_world : Eigen::Vector2d::Zero();
  frame_ = 0;
  for (Sample& s : delay_line_) s = Sample{com_, zmp_, velocity_};
  delay_next_ = 0;
  measurement_ = PlantMeasurement{com_, zmp_, com_, velocity_, Eigen::Vector2d::Zero()};
  rng_.seed(p_.seed);
  normal_.reset();
  fall_reason_ = FallReason::kNone;
  fall_time_ = -1;
  capture_outside_time_ = 0;
  zmp_outside_ = 0;
  capture_outside_ = 0;
  bad_commands_ = 0;
}

bool LipmPlant::setSupportPolygon(std::span<const Eigen::Vector2d> vertices_world) noexcept {
  vertices_ = 0;
  if (vertices_world.size() < 3 ||
      vertices_world.size() > static_cast<std::size_t>(LipmPlantParameters::kMaxVertices)) {
    return false;
  }
  for (const Eigen::Vector2d& v : vertices_world) {
    if (!v.allFinite()) return false;
  }
  std::copy(vertices_world.begin(), vertices_world.end(), polygon_.begin());
  vertices_ = static_cast<int>(vertices_world.size());
  return true;
}

void LipmPlant::integrate(double duration, const Eigen::Vector2d& zmp_begin,
                          const Eigen::Vector2d& zmp_rate, const Eigen::Vector2d& force) noexcept {
  // c'' = omega^2 (c - q), q(t) = q0 + s t with q = p - F / (M omega^2).
  const Eigen::Vector2d q0 = zmp_begin - force / (p_.mass * omega_ * omega_);
  const double ch = std::cosh(omega_ * duration);
  const double sh = std::sinh(omega_ * duration);
  const Eigen::Vector2d offset = com_ - q0;
  const Eigen::Vector2d relative_velocity = velocity_ - zmp_rate;
  com_ = q0 + zmp_rate * duration + offset * ch + relative_velocity * (sh / omega_);
  velocity_ = zmp_rate + offset * (omega_ * sh) + relative_velocity * ch;
}

void LipmPlant::advance(const Eigen::Vector2d& zmp_begin_in,
                        const Eigen::Vector2d& zmp_end_in) noexcept {
  Eigen::Vector2d zmp_begin = zmp_begin_in;
  Eigen::Vector2d zmp_end = zmp_end_in;
  if (!zmp_begin.allFinite() || !zmp_end.allFinite()) {
    ++bad_commands_;
    zmp_begin = zmp_;
    zmp_end = zmp_;
  }
  integratePeriod(zmp_begin, zmp_end);
  zmp_ = zmp_end;
  ++frame_;

  // Delay line and noisy measurement.
  constexpr int kLine = LipmPlantParameters::kMaxDelay + 1;
  delay_line_[static_cast<std::size_t>(delay_next_)] = Sample{com_, zmp_, velocity_};
  const int read = (delay_next_ - p_.delay_frames + kLine) % kLine;
  delay_next_ = (delay_next_ + 1) % kLine;
  const Sample& delayed = delay_line_[static_cast<std::size_t>(read)];
  const double n0 = normal_(rng_);
  const double n1 = normal_(rng_);
  const double n2 = normal_(rng_);
  const double n3 = normal_(rng_);
  measurement_.com_world =
      delayed.com + Eigen::Vector2d(n0 * p_.com_noise_std.x(), n1 * p_.com_noise_std.y());
  measurement_.zmp_world =
      delayed.zmp + Eigen::Vector2d(n2 * p_.zmp_noise_std.x(), n3 * p_.zmp_noise_std.y());
  measurement_.com_exact_world = delayed.com;
  measurement_.com_velocity_world = delayed.velocity;
  // Drawn only when asked for, so that the other channels' noise stays that of the same seed.
  if (p_.gyro_noise_std.any()) {
    const double n4 = normal_(rng_);
    const double n5 = normal_(rng_);
    measurement_.gyro_noise = {n4 * p_.gyro_noise_std.x(), n5 * p_.gyro_noise_std.y()};
  }

  checkFall(zmp_begin, zmp_end);
}

void LipmPlant::integratePeriod(const Eigen::Vector2d& zmp_begin,
                                const Eigen::Vector2d& zmp_end) noexcept {
  const double t0 = static_cast<double>(frame_) * p_.dt;
  const double t1 = static_cast<double>(frame_ + 1) * p_.dt;
  const Eigen::Vector2d rate = (zmp_end - zmp_begin) / p_.dt;

  // Breakpoints: the period's ends and every push event strictly inside it.
  constexpr int kMaxBreaks = 2 * LipmPlantParameters::kMaxPushes + 2;
  std::array<double, kMaxBreaks> breaks;
  int count = 0;
  breaks[static_cast<std::size_t>(count++)] = t0;
  auto addBreak = [&](double t) {
    if (t > t0 && t < t1) breaks[static_cast<std::size_t>(count++)] = t;
  };
  for (int i = 0; i < push_count_; ++i) {
    const Push& push = pushes_[static_cast<std::size_t>(i)];
    addBreak(push.time);
    if (push.kind == PushKind::kForce) addBreak(push.time + push.duration);
  }
  breaks[static_cast<std::size_t>(count++)] = t1;
  std::sort(breaks.begin(), breaks.begin() + count);

  auto applyImpulsesAt = [&](double t) {
    for (int i = 0; i < push_count_; ++i) {
      const Push& push = pushes_[static_cast<std::size_t>(i)];
      if (push.time != t) continue;
      if (push.kind == PushKind::kVelocityChange) velocity_ += push.value;
      if (push.kind == PushKind::kImpulse) velocity_ += push.value / p_.mass;
    }
  };
  applyImpulsesAt(t0);  // impulses at the start of the period (half-open [t0, t1))
  for (int b = 0; b + 1 < count; ++b) {
    const double a = breaks[static_cast<std::size_t>(b)];
    const double e = breaks[static_cast<std::size_t>(b + 1)];
    if (e > a) {
      const double mid = 0.5 * (a + e);
      Eigen::Vector2d force = Eigen::Vector2d::Zero();
      for (int i = 0; i < push_count_; ++i) {
        const Push& push = pushes_[static_cast<std::size_t>(i)];
        if (push.kind == PushKind::kForce && push.time <= mid && mid < push.time + push.duration) {
          force += push.value;
        }
      }
      integrate(e - a, zmp_begin + rate * (a - t0), rate, force);
    }
    if (e < t1 && e > a) applyImpulsesAt(e);
  }
}

Eigen::Vector2d LipmPlant::advanceToCom(const Eigen::Vector2d& com_target_world) noexcept {
  if (!com_target_world.allFinite()) {
    advance(zmp_);  // counted as a bad command, ZMP held
    ++bad_commands_;
    return zmp_;
  }
  // The end CoM is affine in the (constant) ZMP: c_end(p) = c_end(0) + (c_end(1) - c_end(0)) p
  // per axis, pushes included. Evaluate it with two trial integrations from a saved state.
  const Eigen::Vector2d com = com_;
  const Eigen::Vector2d velocity = velocity_;
  auto endCom = [&](const Eigen::Vector2d& zmp) {
    integratePeriod(zmp, zmp);
    const Eigen::Vector2d end = com_;
    com_ = com;
    velocity_ = velocity;
    return end;
  };
  const Eigen::Vector2d at_zero = endCom(Eigen::Vector2d::Zero());
  const Eigen::Vector2d slope = endCom(Eigen::Vector2d::Ones()) - at_zero;  // 1 - cosh(w dt) < 0
  const Eigen::Vector2d zmp = (com_target_world - at_zero).cwiseQuotient(slope);
  advance(zmp.allFinite() ? zmp : zmp_);
  return zmp_;
}

void LipmPlant::checkFall(const Eigen::Vector2d& zmp_begin,
                          const Eigen::Vector2d& zmp_end) noexcept {
  if (vertices_ < 3) {
    zmp_outside_ = 0;
    capture_outside_ = 0;
    return;
  }
  const std::span<const Eigen::Vector2d> polygon(polygon_.data(),
                                                 static_cast<std::size_t>(vertices_));
  zmp_outside_ = std::max(distanceOutside(polygon, zmp_begin), distanceOutside(polygon, zmp_end));
  capture_outside_ = distanceOutside(polygon, capturePoint());
  if (!std::isfinite(capture_outside_)) capture_outside_ = std::numeric_limits<double>::max();
  if (capture_outside_ > p_.capture_margin) {
    capture_outside_time_ += p_.dt;
  } else {
    capture_outside_time_ = 0;
  }
  if (fell()) return;  // latched
  const bool zmp_test = p_.fall_criterion != FallCriterion::kCapturePoint;
  const bool capture_test = p_.fall_criterion != FallCriterion::kZmp;
  if (zmp_test && zmp_outside_ > p_.zmp_tolerance) {
    fall_reason_ = FallReason::kZmpOutside;
  } else if (capture_test && capture_outside_ > p_.capture_margin &&
             capture_outside_time_ >= p_.capture_time - 1e-9) {
    fall_reason_ = FallReason::kCapturePointOutside;
  }
  if (fell()) fall_time_ = time();
}

}  // namespace rstep::sim
