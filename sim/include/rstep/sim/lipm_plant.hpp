// A 3D-LIPM plant to close the walking engine's loop without a rigid-body simulator
// (docs/plant.md states the model, the pushes, the noise and the fall
// criterion).
//
// Model, per horizontal axis (x, y independent), with the ZMP p commanded by the engine (or
// the ZMP needed to follow a commanded CoM, advanceToCom()) and an external horizontal force F
// on the mass M:
//
//     c'' = omega^2 (c - p) + F / M,    omega = sqrt(g / zc)
//
// integrated in closed form over each control period. Within a period (or a part of it between
// push events) the ZMP is linear in time, p(t) = p0 + s t (s = 0: zero-order hold), and F is
// constant, which shifts the ZMP by -F / (M omega^2). With q(t) = p(t) - F/(M omega^2):
//
//     c(t)  = q(t) + (c0 - q0) cosh(omega t) + ((v0 - s) / omega) sinh(omega t)
//     c'(t) = s + (c0 - q0) omega sinh(omega t) + (v0 - s) cosh(omega t)
//
// Pushes: a velocity change dv at a time (or an impulse J: dv = J / M), or a constant force F
// over [t, t + duration]. A period is split at every push boundary inside it, so a push acts at
// exactly its time. Measurements: the CoM and the ZMP delayed by d frames, plus Gaussian noise
// from a std::mt19937_64 seeded with `seed` (four draws per frame in the order com_x, com_y,
// zmp_x, zmp_y, always drawn even for a zero standard deviation, so that the stream does not
// depend on which noise is on; reproducible with the same seed and standard library).
//
// Fall (latched): see FallCriterion and docs/plant.md.
//
// advance(), reset(), setSupportPolygon() and the accessors are noexcept, allocation-free and
// bounded (O(pushes^2 + polygon vertices) per frame, at most kMaxPushes pushes). create()
// returns an Error for invalid parameters or pushes (it may allocate for the message).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string_view>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/polygon.hpp"

namespace rstep::sim {

enum class PushKind : std::uint8_t {
  kVelocityChange,  ///< value = dv [m/s], at `time`
  kImpulse,         ///< value = J [N s], at `time`: dv = J / M
  kForce,           ///< value = F [N], over [time, time + duration]
};

struct Push {
  PushKind kind = PushKind::kImpulse;
  double time = 0;                                  ///< [s] since reset, >= 0
  Eigen::Vector2d value = Eigen::Vector2d::Zero();  ///< world frame (x, y), unit by kind
  double duration = 0;                              ///< [s], > 0 for kForce
};

/// Which test declares a fall (docs/plant.md).
enum class FallCriterion : std::uint8_t {
  /// The commanded ZMP (what the LIPM would need to follow) lies outside the support polygon by
  /// more than zmp_tolerance.
  kZmp,
  /// The capture point c + c'/omega lies outside the support polygon by more than
  /// capture_margin for at least capture_time.
  kCapturePoint,
  /// Either of the two (the default).
  kEither,
};

/// docs/plant.md has the table (name, unit, default, range).
struct LipmPlantParameters {
  static constexpr int kMaxDelay = 32;                      ///< [frames]
  static constexpr int kMaxVertices = 16;                   ///< support polygon
  static constexpr int kMaxPushes = 16;                     ///< pushes per run
  double g = 9.8;                                           ///< [m/s^2], > 0
  double zc = 0.26;                                         ///< CoM height [m], > 0
  double dt = 0.01;                                         ///< control period [s], > 0
  double mass = 5.3054;                                     ///< M [kg], > 0 (the Nao's total mass)
  Eigen::Vector2d com_noise_std = Eigen::Vector2d::Zero();  ///< [m], >= 0
  Eigen::Vector2d zmp_noise_std = Eigen::Vector2d::Zero();  ///< [m], >= 0
  /// Noise of the gyroscope's (roll, pitch) rates that LipmRobot reports [rad/s], >= 0.
  Eigen::Vector2d gyro_noise_std = Eigen::Vector2d::Zero();
  int delay_frames = 0;  ///< d, 0..kMaxDelay
  std::uint64_t seed = 1;
  FallCriterion fall_criterion = FallCriterion::kEither;
  double zmp_tolerance = 0.005;  ///< [m], >= 0
  double capture_margin = 0.02;  ///< [m], >= 0
  double capture_time = 0.3;     ///< [s], >= 0
};

std::optional<Error> validate(const LipmPlantParameters& parameters);
std::optional<Error> validate(const Push& push, int index);

/// What the plant's sensors report for a frame.
struct PlantMeasurement {
  Eigen::Vector2d com_world = Eigen::Vector2d::Zero();           ///< [m], delayed and noisy
  Eigen::Vector2d zmp_world = Eigen::Vector2d::Zero();           ///< [m], delayed and noisy
  Eigen::Vector2d com_exact_world = Eigen::Vector2d::Zero();     ///< [m], delayed, no noise
  Eigen::Vector2d com_velocity_world = Eigen::Vector2d::Zero();  ///< [m/s], delayed, no noise
  /// This frame's gyroscope noise, (roll, pitch) [rad/s] (gyro_noise_std; 0 without).
  Eigen::Vector2d gyro_noise = Eigen::Vector2d::Zero();
};

enum class FallReason : std::uint8_t { kNone, kZmpOutside, kCapturePointOutside };
/// "zmp_outside", "capture_point_outside" ("" for kNone), as summary.json spells them.
std::string_view name(FallReason reason);

// Support polygons: convexHull, distanceOutside, projectIntoPolygon
// (rstep/core/common/polygon.hpp).

class LipmPlant {
 public:
  [[nodiscard]] static Expected<LipmPlant> create(const LipmPlantParameters& parameters,
                                                  std::span<const Push> pushes = {});

  /// Back to time 0, the given CoM state, the pushes pending, no fall, the noise restarted
  /// from the seed, the delay line filled with this state.
  void reset(const Eigen::Vector2d& com_world, const Eigen::Vector2d& com_velocity_world,
             const Eigen::Vector2d& zmp_world) noexcept;
  /// Adds a push (false if the list is full or the push is invalid or in the past).
  bool addPush(const Push& push) noexcept;

  /// The support polygon for the fall test (convex, world frame, 3..kMaxVertices vertices);
  /// false (and no polygon: no fall test) if not valid.
  bool setSupportPolygon(std::span<const Eigen::Vector2d> vertices_world) noexcept;

  /// One control period with the ZMP held at `zmp_world`.
  void advance(const Eigen::Vector2d& zmp_world) noexcept { advance(zmp_world, zmp_world); }
  /// One control period with the ZMP linear from `zmp_begin` to `zmp_end`. A non-finite ZMP
  /// is replaced by the last one (and counted in badCommands()).
  void advance(const Eigen::Vector2d& zmp_begin, const Eigen::Vector2d& zmp_end) noexcept;

  /// Driven by the commanded CoM instead: one period with the constant ZMP that brings the CoM
  /// to `com_target_world` at the end of the period (pushes of the period included), i.e. the
  /// ZMP the LIPM would need to follow the command; returns that ZMP. It is
  ///     p = (c_target - c0 cosh(w dt) - (v0 / w) sinh(w dt)) / (1 - cosh(w dt))
  /// (without pushes; with pushes the force's effect is removed first). Sensitive by design: a
  /// CoM command that is not smooth needs a large ZMP, which the fall test then sees.
  Eigen::Vector2d advanceToCom(const Eigen::Vector2d& com_target_world) noexcept;

  [[nodiscard]] const PlantMeasurement& measurement() const noexcept { return measurement_; }
  [[nodiscard]] const Eigen::Vector2d& com() const noexcept { return com_; }
  [[nodiscard]] const Eigen::Vector2d& comVelocity() const noexcept { return velocity_; }
  [[nodiscard]] const Eigen::Vector2d& zmp() const noexcept { return zmp_; }
  [[nodiscard]] Eigen::Vector2d capturePoint() const noexcept { return com_ + velocity_ / omega_; }
  [[nodiscard]] double time() const noexcept { return static_cast<double>(frame_) * p_.dt; }
  [[nodiscard]] std::int64_t frame() const noexcept { return frame_; }
  [[nodiscard]] double omega() const noexcept { return omega_; }
  [[nodiscard]] bool fell() const noexcept { return fall_reason_ != FallReason::kNone; }
  [[nodiscard]] FallReason fallReason() const noexcept { return fall_reason_; }
  /// Time of the fall [s] (end of the period in which it was declared); < 0 if none.
  [[nodiscard]] double fallTime() const noexcept { return fall_time_; }
  /// Distances outside the polygon at the end of the last period [m] (0 inside).
  [[nodiscard]] double zmpOutside() const noexcept { return zmp_outside_; }
  [[nodiscard]] double capturePointOutside() const noexcept { return capture_outside_; }
  [[nodiscard]] int badCommands() const noexcept { return bad_commands_; }
  [[nodiscard]] const LipmPlantParameters& parameters() const noexcept { return p_; }

 private:
  explicit LipmPlant(const LipmPlantParameters& parameters) noexcept;
  void integrate(double duration, const Eigen::Vector2d& zmp_begin, const Eigen::Vector2d& zmp_rate,
                 const Eigen::Vector2d& force) noexcept;
  void integratePeriod(const Eigen::Vector2d& zmp_begin, const Eigen::Vector2d& zmp_end) noexcept;
  void checkFall(const Eigen::Vector2d& zmp_begin, const Eigen::Vector2d& zmp_end) noexcept;

  LipmPlantParameters p_;
  double omega_ = 0;
  std::array<Push, LipmPlantParameters::kMaxPushes> pushes_{};
  int push_count_ = 0;

  Eigen::Vector2d com_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_ = Eigen::Vector2d::Zero();
  std::int64_t frame_ = 0;

  struct Sample {
    Eigen::Vector2d com = Eigen::Vector2d::Zero();
    Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  };
  std::array<Sample, LipmPlantParameters::kMaxDelay + 1> delay_line_{};
  int delay_next_ = 0;
  PlantMeasurement measurement_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};

  std::array<Eigen::Vector2d, LipmPlantParameters::kMaxVertices> polygon_{};
  int vertices_ = 0;
  FallReason fall_reason_ = FallReason::kNone;
  double fall_time_ = -1;
  double capture_outside_time_ = 0;
  double zmp_outside_ = 0;
  double capture_outside_ = 0;
  int bad_commands_ = 0;
};

}  // namespace rstep::sim
