#include "rstep/core/planning/pattern_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace rstep {

namespace {

constexpr double kTolerance = 1e-12;  // [m]: a step exactly at a limit is within it

double wrapAngle(double a) noexcept {
  return std::remainder(a, 2 * std::numbers::pi);  // in [-pi, pi]
}

double finiteOrZero(double v) noexcept { return std::isfinite(v) ? v : 0.0; }

/// Restricts [lo, hi] to the m for which c0 + c1 m lies in [a, b].
void restrict(double c0, double c1, double a, double b, double& lo, double& hi) noexcept {
  if (std::abs(c1) < 1e-12) {
    if (c0 < a - kTolerance || c0 > b + kTolerance) {
      lo = 1;
      hi = 0;  // empty
    }
    return;
  }
  double m0 = (a - c0) / c1;
  double m1 = (b - c0) / c1;
  if (m0 > m1) std::swap(m0, m1);
  lo = std::max(lo, m0);
  hi = std::min(hi, m1);
}

}  // namespace

double turningClearance(const WalkingParameters& parameters, double relative_yaw) noexcept {
  return parameters.foot.back * std::sin(std::min(std::abs(relative_yaw), std::numbers::pi / 2));
}

Pose2 relativePose(const Pose2& support_world, const Pose2& landing_world) noexcept {
  const double c = std::cos(support_world.yaw);
  const double s = std::sin(support_world.yaw);
  const double dx = landing_world.x - support_world.x;
  const double dy = landing_world.y - support_world.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(landing_world.yaw - support_world.yaw)};
}

Pose2 composePose(const Pose2& support_world, const Pose2& relative) noexcept {
  const double c = std::cos(support_world.yaw);
  const double s = std::sin(support_world.yaw);
  return {support_world.x + c * relative.x - s * relative.y,
          support_world.y + s * relative.x + c * relative.y, support_world.yaw + relative.yaw};
}

Expected<PatternGenerator> PatternGenerator::create(const WalkingParameters& parameters,
                                                    int horizon_frames) {
  if (auto e = validate(parameters)) return *e;
  if (horizon_frames < 1 || horizon_frames > 100000) {
    return Error{"walking.horizon", std::to_string(horizon_frames),
                 "must be in 1..100000 (frames; preview N plus a margin)"};
  }
  return PatternGenerator(parameters, horizon_frames);
}

PatternGenerator::PatternGenerator(const WalkingParameters& parameters, int horizon_frames)
    : parameters_(parameters), horizon_(horizon_frames) {
  // The shortest entry: a step, a start (its transfer plus a single support) or a stand
  // after a stop (at least its transfer back between the feet).
  const int shortest =
      std::max(1, std::min({parameters.stepFrames(),
                            parameters.startFrames() + parameters.singleSupportFrames(),
                            parameters.stopFrames()}));
  // Entries overlapping [now, now + horizon], their predecessor, and room to append.
  capacity_ = (horizon_frames + 1) / shortest + 6;
  ring_.resize(static_cast<std::size_t>(capacity_));
  reset(Pose2{}, 0);
}

void PatternGenerator::reset(const Pose2& centre_world, std::int64_t frame) noexcept {
  const double d = parameters_.lateral_distance;
  head_ = 0;
  count_ = 0;
  next_id_ = 1;
  now_ = frame;
  has_frame_ = false;
  walk_requested_ = false;
  filtered_.setZero();
  commanded_.setZero();
  target_.setZero();
  Footstep stand;
  stand.kind = Footstep::Kind::kStand;
  stand.landing = false;
  stand.side = Side::kLeft;
  stand.support_world = composePose(centre_world, Pose2{0, d, 0});
  stand.other_world = composePose(centre_world, Pose2{0, -d, 0});
  stand.begin_frame = frame;
  stand.ss_begin_frame = frame;
  stand.end_frame = Footstep::kOpenEnd;
  append(stand);
}

bool PatternGenerator::append(const Footstep& step) noexcept {
  if (count_ >= capacity_) return false;
  Footstep& slot = ring_[static_cast<std::size_t>((head_ + count_) % capacity_)];
  slot = step;
  slot.id = next_id_++;
  ++count_;
  return true;
}

void PatternGenerator::filterRequest(const WalkRequest& request) noexcept {
  const WalkingParameters& p = parameters_;
  walk_requested_ = request.walk;
  Eigen::Vector3d v(finiteOrZero(request.vx), finiteOrZero(request.vy),
                    finiteOrZero(request.vtheta));
  if (!request.walk) v.setZero();
  // Speed limits per axis, then jointly (an ellipsoid through the three limits), so that the
  // combination of full speeds is not planned as one impossible step.
  const Eigen::Vector3d limit(v.x() >= 0 ? p.max_speed_forward : p.max_speed_backward,
                              p.max_speed_sideways, p.max_speed_turn);
  double r2 = 0;
  for (int i = 0; i < 3; ++i) {
    v(i) = std::clamp(v(i), -limit(i), limit(i));
    if (limit(i) > 0) r2 += (v(i) / limit(i)) * (v(i) / limit(i));
  }
  if (r2 > 1) v /= std::sqrt(r2);
  target_ = v;

  // First-order filter on the request; a stop skips it (the acceleration limits alone bring
  // the speed to exactly zero, so that the closing step comes at a known time).
  if (!request.walk) {
    filtered_.setZero();
  } else {
    const double alpha = p.request_time_constant > 0
                             ? 1.0 - std::exp(-p.frame_period / p.request_time_constant)
                             : 1.0;
    filtered_ += alpha * (target_ - filtered_);
  }
  const Eigen::Vector3d accel(p.max_accel_forward, p.max_accel_sideways, p.max_accel_turn);
  for (int i = 0; i < 3; ++i) {
    const double dv_max = accel(i) * p.frame_period;
    commanded_(i) += std::clamp(filtered_(i) - commanded_(i), -dv_max, dv_max);
  }
}

void PatternGenerator::update(std::int64_t frame, const WalkRequest& request) noexcept {
  if (!has_frame_ || frame > now_) filterRequest(request);
  has_frame_ = true;
  now_ = std::max(now_, frame);
  // Drop entries that ended, keeping the predecessor of the current one.
  while (count_ >= 2 && step(1).end_frame <= now_) {
    head_ = (head_ + 1) % capacity_;
    --count_;
  }
  planAhead();
}

void PatternGenerator::planAhead() noexcept {
  const std::int64_t reach = now_ + horizon_;
  for (int guard = 0; guard < capacity_; ++guard) {
    Footstep& last = at(count_ - 1);
    if (last.kind == Footstep::Kind::kStand) {
      if (!walk_requested_) return;
      // Start after the horizon: the samples already planned (standing) stay as they are.
      const std::int64_t old_end = last.end_frame;
      last.end_frame = std::max(reach + 1, last.ss_begin_frame);
      // The foot on the side of the motion swings first (opens the stance): the other supports.
      Side leading = Side::kLeft;
      if (target_.y() != 0) {
        leading = target_.y() > 0 ? Side::kLeft : Side::kRight;
      } else if (target_.z() != 0) {
        leading = target_.z() > 0 ? Side::kLeft : Side::kRight;
      }
      Footstep start;
      start.kind = Footstep::Kind::kStart;
      start.landing = false;
      start.side = opposite(leading);
      start.support_world = start.side == Side::kLeft ? last.left() : last.right();
      start.other_world = start.side == Side::kLeft ? last.right() : last.left();
      start.speed_robot = commanded_;
      start.begin_frame = last.end_frame;
      start.ss_begin_frame = start.begin_frame + parameters_.startFrames();
      start.end_frame = start.ss_begin_frame + parameters_.singleSupportFrames();
      if (!append(start)) {
        at(count_ - 1).end_frame = old_end;
        return;
      }
      continue;
    }
    if (last.end_frame > reach) return;
    const bool final_stand = !walk_requested_ && commanded_.isZero(0.0);
    if (!append(nextStep(last, final_stand))) return;
  }
}

Footstep PatternGenerator::nextStep(const Footstep& last, bool final_stand) const noexcept {
  const WalkingParameters& p = parameters_;
  const double d = p.lateral_distance;
  Footstep next;
  next.side = opposite(last.side);
  const double s = sign(next.side);
  next.other_world = last.support_world;
  next.landing = true;
  next.begin_frame = last.end_frame;
  Pose2 rel{0, s * 2 * d, 0};
  if (final_stand) {
    // Close the stance: parallel to the support foot at the nominal distance.
    next.kind = Footstep::Kind::kStand;
    next.ss_begin_frame = next.begin_frame + p.stopFrames();
    next.end_frame = Footstep::kOpenEnd;
  } else {
    next.kind = Footstep::Kind::kStep;
    next.speed_robot = commanded_;
    next.ss_begin_frame = next.begin_frame + p.doubleSupportFrames();
    next.end_frame = next.ss_begin_frame + p.singleSupportFrames();
    const double t = p.stepFrames() * p.frame_period;
    const double vx = commanded_.x();
    const double vy = commanded_.y();
    const double vt = commanded_.z();
    // The leading foot opens (sideways or turning), the other one closes again.
    const double open_y = vy * s > 0 ? 2 * std::abs(vy) * t : 0.0;
    const double yaw = vt * s > 0 ? std::clamp(2 * vt * t, -p.reach_yaw_max, p.reach_yaw_max) : 0.0;
    const double clearance = turningClearance(p, yaw);
    const double x = vx * t - s * d * std::sin(yaw);  // turn about the midpoint of the feet
    const double lateral = 2 * d + open_y + clearance;
    rel.x = std::clamp(x, p.reach_x_min, p.reach_x_max);
    rel.y = s * std::max(std::min(lateral, p.reach_y_max), p.min_lateral_distance + clearance);
    rel.yaw = yaw;
  }
  next.support_world = composePose(last.support_world, rel);
  return next;
}

int PatternGenerator::indexAt(std::int64_t frame) const noexcept {
  for (int i = count_ - 1; i >= 0; --i) {
    const Footstep& e = step(i);
    if (e.begin_frame <= frame) return frame < e.end_frame ? i : -1;
  }
  return -1;
}

int PatternGenerator::indexOf(std::int64_t step_id) const noexcept {
  for (int i = 0; i < count_; ++i) {
    if (step(i).id == step_id) return i;
  }
  return -1;
}

Stance PatternGenerator::stanceAt(std::int64_t frame) const noexcept {
  Stance stance;
  const int i = indexAt(frame);
  if (i < 0) return stance;
  const Footstep& e = step(i);
  stance.step = &e;
  stance.support = e.side;
  stance.left_world = e.left();
  stance.right_world = e.right();
  stance.swing_target_world = e.other_world;
  if (frame < e.ss_begin_frame) {
    stance.phase = Phase::kDoubleSupport;
  } else if (e.kind == Footstep::Kind::kStand) {
    stance.phase = Phase::kStanding;
  } else {
    stance.phase = Phase::kSingleSupport;
    if (i + 1 < count_) stance.swing_target_world = step(i + 1).support_world;
  }
  return stance;
}

WalkState PatternGenerator::state() const noexcept {
  const int i = indexAt(now_);
  if (i < 0) return WalkState::kStanding;
  const Footstep& e = step(i);
  const bool later = i + 1 < count_;
  switch (e.kind) {
    case Footstep::Kind::kStand:
      if (later) return WalkState::kStarting;
      if (e.landing && now_ < e.ss_begin_frame) return WalkState::kStopping;
      return WalkState::kStanding;
    case Footstep::Kind::kStart:
      return WalkState::kStarting;
    case Footstep::Kind::kStep:
      break;
  }
  if (!walk_requested_ || step(count_ - 1).kind == Footstep::Kind::kStand) {
    return WalkState::kStopping;
  }
  return WalkState::kWalking;
}

std::array<double, 2> PatternGenerator::rangeOf(int i, int axis) const noexcept {
  const WalkingParameters& p = parameters_;
  const Footstep& e = step(i);
  const Pose2 rel = relativePose(e.other_world, e.support_world);
  const double s = sign(e.side);
  const double c = std::cos(e.other_world.yaw);
  const double sn = std::sin(e.other_world.yaw);
  // The world axis seen in the support foot's frame.
  const double ux = axis == 0 ? c : sn;
  const double uy = axis == 0 ? -sn : c;
  double lo = -1e9;
  double hi = 1e9;
  restrict(rel.x, ux, p.reach_x_min, p.reach_x_max, lo, hi);
  restrict(s * rel.y, s * uy, p.min_lateral_distance + turningClearance(p, rel.yaw), p.reach_y_max,
           lo, hi);
  if (lo > hi) return {0.0, 0.0};
  return {lo, hi};
}

std::array<double, 2> PatternGenerator::modificationRange(std::int64_t step_id,
                                                          int axis) const noexcept {
  const int i = indexOf(step_id);
  if (i < 0 || (axis != 0 && axis != 1)) return {0.0, 0.0};
  const Footstep& e = step(i);
  if (!e.landing || e.begin_frame <= now_) return {0.0, 0.0};
  return rangeOf(i, axis);
}

unsigned PatternGenerator::vetoFor(std::int64_t step_id, int axis, double amount) const noexcept {
  const int i = indexOf(step_id);
  if (i < 0) return kVetoNotPlanned;
  const Footstep& e = step(i);
  if (!e.landing || e.begin_frame <= now_) return kVetoNotPlanned;
  if ((axis != 0 && axis != 1) || !std::isfinite(amount)) return kVetoBadAmount;
  const WalkingParameters& p = parameters_;
  Pose2 moved = e.support_world;
  (axis == 0 ? moved.x : moved.y) += amount;
  const Pose2 rel = relativePose(e.other_world, moved);
  const double lateral = sign(e.side) * rel.y;
  unsigned veto = kVetoNone;
  if (rel.x < p.reach_x_min - kTolerance || rel.x > p.reach_x_max + kTolerance ||
      lateral > p.reach_y_max + kTolerance) {
    veto |= kVetoOutsideReach;
  }
  if (lateral < p.min_lateral_distance + turningClearance(p, rel.yaw) - kTolerance) {
    veto |= kVetoTooClose;
  }
  if (lateral < 0) veto |= kVetoCrossing;
  return veto;
}

ModificationResult PatternGenerator::applyModification(std::int64_t step_id, int axis,
                                                       double amount) noexcept {
  ModificationResult result;
  const unsigned veto = vetoFor(step_id, axis, amount);
  if ((veto & (kVetoNotPlanned | kVetoBadAmount)) != 0) {
    result.veto = veto;
    return result;
  }
  const int i = indexOf(step_id);
  const std::array<double, 2> range = rangeOf(i, axis);
  const double m = std::clamp(amount, range[0], range[1]);
  for (int j = i; j < count_; ++j) {
    Footstep& e = at(j);
    (axis == 0 ? e.support_world.x : e.support_world.y) += m;
    if (j > i) (axis == 0 ? e.other_world.x : e.other_world.y) += m;
  }
  at(i).modification_world(axis) += m;
  result.applied = true;
  result.amount = m;
  result.veto = veto;
  return result;
}

int PatternGenerator::plannedSteps(std::span<PlannedStep> out,
                                   const Eigen::Vector2d& probe_world) const noexcept {
  int written = 0;
  const double margin = parameters_.veto_margin;
  for (int i = 0; i < count_ && written < static_cast<int>(out.size()); ++i) {
    const Footstep& e = step(i);
    if (!e.landing || e.begin_frame <= now_) continue;
    PlannedStep planned;
    planned.id = e.id;
    planned.begin_frame = e.begin_frame;
    for (int axis = 0; axis < 2; ++axis) {
      const double probe = probe_world(axis);
      bool vetoed = false;
      if (probe != 0 && std::isfinite(probe)) {
        vetoed = vetoFor(e.id, axis, probe) != kVetoNone;
      } else {
        const std::array<double, 2> range = rangeOf(i, axis);
        vetoed = range[1] < margin || range[0] > -margin;
      }
      planned.veto[static_cast<std::size_t>(axis)] = vetoed;
    }
    out[static_cast<std::size_t>(written++)] = planned;
  }
  return written;
}

}  // namespace rstep
