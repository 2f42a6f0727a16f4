// Loads the walking engine's parameters (rstep::EngineParameters) from YAML, e.g.
// data/engine/default.yaml. docs/engine.md and docs/parameters.md document every key.
//
// Layout: one map per part, keys named as the struct fields (the dotted key is the name errors
// print, e.g. "walking.step_duration"):
//   preview: g, zc, dt, preview, qe, qx, r, ql (3 diagonal entries), ro (2), rv,
//            discretization
//   step_modifier: enabled, kmax, mmax (x, y), min_lead, max_lead, dead_band
//   walking: every WalkingParameters field (the foot outline comes from the robot description)
//   swing: forward_fractions (5), height_fractions (5), apex_is_step_height, ramp_fraction
//   orientation: gamma1, gamma2
//   sensors: delay_frames, pivot (support_foot | under_com), tilt_source (torso |
//            support_sole), com_filter_time, zmp_filter_time, velocity_filter_time,
//            control_period, max_joint_angle, max_body_angle, max_hold_frames,
//            max_angular_velocity, max_acceleration, max_fsr_force, min_foot_load
//   arms: shoulder_pitch, shoulder_roll, elbow_yaw, elbow_roll, wrist_yaw, swing_gain
//   fall: enabled, max_tilt, max_com_distance (the fall guard)
//   engine: observer_feedback, orientation_control, ik_veto, saturate_observed_zmp,
//           anti_windup, step_adjustment, feedback, authors_zmp_ratio, com_iterations,
//           torso_pitch, horizon_margin, modified_step_threshold
// Every key is optional: an absent key keeps the library default. An unknown key is refused
// (a typo must not silently keep a default). The values are then checked by
// rstep::validate(EngineParameters).
#pragma once

#include <filesystem>
#include <string_view>

#include "rstep/core/expected.hpp"
#include "rstep/core/walking_engine.hpp"

namespace rstep::config {

Expected<EngineParameters> loadEngineParameters(const std::filesystem::path& path);
Expected<EngineParameters> parseEngineParameters(std::string_view yaml,
                                                 std::string_view source = "<string>");

}  // namespace rstep::config
