// data/engine/default.yaml holds the library defaults; the loader refuses unknown keys, wrong
// types and out-of-range values by name.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "rstep/config/engine_loader.hpp"

namespace rstep {
namespace {

std::string messageOf(std::string_view yaml) {
  auto p = config::parseEngineParameters(yaml, "test.yaml");
  return p ? std::string("accepted") : p.error().message();
}

TEST(EngineLoader, DefaultFileEqualsTheLibraryDefaults) {
  auto loaded = config::loadEngineParameters(RSTEP_SOURCE_DIR "/data/engine/default.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message();
  const EngineParameters d;
  const EngineParameters& p = *loaded;
  EXPECT_EQ(p.preview.g, d.preview.g);
  EXPECT_EQ(p.preview.zc, d.preview.zc);
  EXPECT_EQ(p.preview.preview, d.preview.preview);
  EXPECT_EQ(p.preview.qe, d.preview.qe);
  EXPECT_EQ(p.preview.qx, d.preview.qx);
  EXPECT_EQ(p.preview.r, d.preview.r);
  EXPECT_EQ(p.preview.ql, d.preview.ql);
  EXPECT_EQ(p.preview.ro, d.preview.ro);
  EXPECT_EQ(p.preview.rv, d.preview.rv);
  EXPECT_EQ(p.preview.dt, d.preview.dt);
  EXPECT_EQ(p.preview.discretization, d.preview.discretization);
  EXPECT_EQ(p.modifier.enabled, d.modifier.enabled);
  EXPECT_EQ(p.modifier.kmax, d.modifier.kmax);
  EXPECT_EQ(p.modifier.mmax, d.modifier.mmax);
  EXPECT_EQ(p.modifier.min_lead, d.modifier.min_lead);
  EXPECT_EQ(p.modifier.max_lead, d.modifier.max_lead);
  EXPECT_EQ(p.modifier.dead_band, d.modifier.dead_band);
  const WalkingParameters& w = p.walking;
  const WalkingParameters& dw = d.walking;
  for (auto [a, b] : {std::pair{w.step_duration, dw.step_duration},
                      {w.double_support_ratio, dw.double_support_ratio},
                      {w.lateral_distance, dw.lateral_distance},
                      {w.min_lateral_distance, dw.min_lateral_distance},
                      {w.reach_x_min, dw.reach_x_min},
                      {w.reach_x_max, dw.reach_x_max},
                      {w.reach_y_max, dw.reach_y_max},
                      {w.reach_yaw_max, dw.reach_yaw_max},
                      {w.step_height, dw.step_height},
                      {w.max_speed_forward, dw.max_speed_forward},
                      {w.max_speed_backward, dw.max_speed_backward},
                      {w.max_speed_sideways, dw.max_speed_sideways},
                      {w.max_speed_turn, dw.max_speed_turn},
                      {w.max_accel_forward, dw.max_accel_forward},
                      {w.request_time_constant, dw.request_time_constant},
                      {w.zmp_margin, dw.zmp_margin},
                      {w.zmp_x_travel_max, dw.zmp_x_travel_max},
                      {w.zmp_y_transfer, dw.zmp_y_transfer},
                      {w.veto_margin, dw.veto_margin},
                      {w.frame_period, dw.frame_period},
                      {w.start_duration, dw.start_duration},
                      {w.stop_duration, dw.stop_duration},
                      {w.max_accel_sideways, dw.max_accel_sideways},
                      {w.max_accel_turn, dw.max_accel_turn},
                      {w.zmp_x_offset, dw.zmp_x_offset},
                      {w.zmp_y_peak, dw.zmp_y_peak}}) {
    EXPECT_EQ(a, b);
  }
  EXPECT_EQ(p.swing.forward_fractions, d.swing.forward_fractions);
  EXPECT_EQ(p.swing.height_fractions, d.swing.height_fractions);
  EXPECT_EQ(p.swing.apex_is_step_height, d.swing.apex_is_step_height);
  EXPECT_EQ(p.swing.ramp_fraction, d.swing.ramp_fraction);
  EXPECT_EQ(p.orientation.gamma1, d.orientation.gamma1);
  EXPECT_EQ(p.orientation.gamma2, d.orientation.gamma2);
  EXPECT_EQ(p.sensors.delay_frames, d.sensors.delay_frames);
  EXPECT_EQ(p.sensors.max_angular_velocity, d.sensors.max_angular_velocity);
  EXPECT_EQ(p.sensors.max_acceleration, d.sensors.max_acceleration);
  EXPECT_EQ(p.sensors.pivot, d.sensors.pivot);
  EXPECT_EQ(p.sensors.tilt_source, d.sensors.tilt_source);
  EXPECT_EQ(p.sensors.com_source, d.sensors.com_source);
  EXPECT_EQ(p.sensors.com_filter_time, d.sensors.com_filter_time);
  EXPECT_EQ(p.sensors.zmp_filter_time, d.sensors.zmp_filter_time);
  EXPECT_EQ(p.sensors.velocity_filter_time, d.sensors.velocity_filter_time);
  EXPECT_EQ(p.sensors.control_period, d.sensors.control_period);
  EXPECT_EQ(p.sensors.max_joint_angle, d.sensors.max_joint_angle);
  EXPECT_EQ(p.sensors.max_body_angle, d.sensors.max_body_angle);
  EXPECT_EQ(p.sensors.max_hold_frames, d.sensors.max_hold_frames);
  EXPECT_EQ(p.sensors.max_fsr_force, d.sensors.max_fsr_force);
  EXPECT_EQ(p.sensors.min_foot_load, d.sensors.min_foot_load);
  EXPECT_EQ(p.arms.shoulder_pitch, d.arms.shoulder_pitch);
  EXPECT_EQ(p.arms.shoulder_roll, d.arms.shoulder_roll);
  EXPECT_EQ(p.arms.elbow_yaw, d.arms.elbow_yaw);
  EXPECT_EQ(p.arms.wrist_yaw, d.arms.wrist_yaw);
  EXPECT_EQ(p.observer_feedback, d.observer_feedback);
  EXPECT_EQ(p.orientation_control, d.orientation_control);
  EXPECT_EQ(p.ik_veto, d.ik_veto);
  EXPECT_EQ(p.step_adjustment, d.step_adjustment);
  EXPECT_EQ(p.feedback, d.feedback);
  EXPECT_EQ(p.authors_zmp_ratio, d.authors_zmp_ratio);
  EXPECT_EQ(p.torso_pitch, d.torso_pitch);
  EXPECT_EQ(p.horizon_margin, d.horizon_margin);
  EXPECT_EQ(p.arms.swing_gain, d.arms.swing_gain);
  EXPECT_EQ(p.arms.elbow_roll, d.arms.elbow_roll);
  EXPECT_EQ(p.com_iterations, d.com_iterations);
  EXPECT_EQ(p.saturate_observed_zmp, d.saturate_observed_zmp);
  EXPECT_EQ(p.anti_windup, d.anti_windup);
  EXPECT_EQ(p.fall.enabled, d.fall.enabled);
  EXPECT_EQ(p.fall.max_tilt, d.fall.max_tilt);
  EXPECT_EQ(p.fall.max_com_distance, d.fall.max_com_distance);
  EXPECT_EQ(p.modified_step_threshold, d.modified_step_threshold);
}

TEST(EngineLoader, EmptyOrPartialFilesKeepTheDefaults) {
  auto empty = config::parseEngineParameters("", "empty.yaml");
  ASSERT_TRUE(empty);
  EXPECT_EQ(empty->modifier.kmax, 1);
  auto partial = config::parseEngineParameters("step_modifier:\n  kmax: 3\n  enabled: false\n");
  ASSERT_TRUE(partial) << partial.error().message();
  EXPECT_EQ(partial->modifier.kmax, 3);
  EXPECT_FALSE(partial->modifier.enabled);
  EXPECT_EQ(partial->walking.step_duration, WalkingParameters{}.step_duration);
  for (const auto& [text, mode] : {std::pair{"none", AntiWindup::kNone},
                                   {"held_error", AntiWindup::kHeldError},
                                   {"freeze", AntiWindup::kFreeze}}) {
    auto windup = config::parseEngineParameters(std::string("engine:\n  anti_windup: ") + text);
    ASSERT_TRUE(windup) << windup.error().message();
    EXPECT_EQ(windup->anti_windup, mode) << text;
  }
  for (const auto& [text, mode] : {std::pair{"algorithm1", StepAdjustment::kAlgorithm1},
                                   {"capture_point", StepAdjustment::kCapturePoint}}) {
    auto adjustment =
        config::parseEngineParameters(std::string("engine:\n  step_adjustment: ") + text);
    ASSERT_TRUE(adjustment) << adjustment.error().message();
    EXPECT_EQ(adjustment->step_adjustment, mode) << text;
  }
  auto authors =
      config::parseEngineParameters("engine:\n  feedback: authors\n  authors_zmp_ratio: 0.5\n");
  ASSERT_TRUE(authors) << authors.error().message();
  EXPECT_EQ(authors->feedback, FeedbackStructure::kAuthors);
  EXPECT_EQ(authors->authors_zmp_ratio, 0.5);
  EXPECT_FALSE(authors->authors_velocity);
  auto velocity =
      config::parseEngineParameters("engine:\n  feedback: authors\n  authors_velocity: true\n");
  ASSERT_TRUE(velocity) << velocity.error().message();
  EXPECT_TRUE(velocity->authors_velocity);
  EXPECT_EQ(messageOf("engine:\n  feedback: both\n").rfind("engine.feedback", 0), 0u)
      << messageOf("engine:\n  feedback: both\n");
  auto fall = config::parseEngineParameters("fall:\n  enabled: false\n  max_tilt: 0.6\n");
  ASSERT_TRUE(fall) << fall.error().message();
  EXPECT_FALSE(fall->fall.enabled);
  EXPECT_EQ(fall->fall.max_tilt, 0.6);
  EXPECT_EQ(fall->fall.max_com_distance, FallParameters{}.max_com_distance);
}

TEST(EngineLoader, RefusesByName) {
  EXPECT_EQ(messageOf("walking:\n  step_durtion: 0.3\n").rfind("walking.step_durtion", 0), 0u)
      << messageOf("walking:\n  step_durtion: 0.3\n");
  EXPECT_NE(messageOf("walking:\n  step_durtion: 0.3\n").find("step_duration"), std::string::npos);
  EXPECT_EQ(
      messageOf("walking:\n  step_duration: fast\n").rfind("walking.step_duration = 'fast'", 0),
      0u);
  EXPECT_EQ(messageOf("step_modifier:\n  kmax: 1.5\n").rfind("step_modifier.kmax", 0), 0u);
  EXPECT_EQ(messageOf("step_modifier:\n  enabled: yes please\n").rfind("step_modifier.enabled", 0),
            0u);
  EXPECT_EQ(messageOf("preview:\n  discretization: rk4\n").rfind("preview.discretization", 0), 0u);
  EXPECT_EQ(messageOf("engine:\n  anti_windup: 2\n").rfind("engine.anti_windup", 0), 0u)
      << messageOf("engine:\n  anti_windup: 2\n");
  EXPECT_EQ(messageOf("preview:\n  ql: [1, 2]\n").rfind("preview.ql", 0), 0u);
  EXPECT_EQ(messageOf("fall:\n  max_tilt: 3\n").rfind("fall.max_tilt = 3", 0), 0u)
      << messageOf("fall:\n  max_tilt: 3\n");
  // In range: rstep::validate's message.
  EXPECT_EQ(messageOf("preview:\n  zc: -1\n").rfind("preview.zc = -1", 0), 0u)
      << messageOf("preview:\n  zc: -1\n");
  EXPECT_EQ(messageOf("walking:\n  frame_period: 0.02\n").rfind("walking.frame_period = 0.02", 0),
            0u);
  EXPECT_EQ(messageOf("robots:\n  x: 1\n").rfind("robots", 0), 0u);
  EXPECT_EQ(messageOf("walking: [1, 2\n").rfind("file = test.yaml line", 0), 0u);
  auto missing = config::loadEngineParameters("/nonexistent/engine.yaml");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().parameter, "file");
}

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(EngineLoader, DefaultFileIsWhatRstepConfigDefaultsWrites) {
  EXPECT_EQ(fileText(RSTEP_SOURCE_DIR "/data/engine/default.yaml"),
            config::engineParametersYaml(EngineParameters{}))
      << "regenerate it: rstep config --defaults > data/engine/default.yaml";
}

TEST(EngineLoader, EveryShippedFileGivesTheSameParametersWrittenAndReadBack) {
  for (const char* name :
       {"default", "mujoco", "mujoco_real_nao", "mujoco_real_nao_legs", "lipm_noise"}) {
    auto loaded = config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR "/data/engine/") +
                                               name + ".yaml");
    ASSERT_TRUE(loaded) << loaded.error().message();
    const std::string written = config::engineParametersYaml(*loaded);
    auto again = config::parseEngineParameters(written, name);
    ASSERT_TRUE(again) << again.error().message();
    EXPECT_EQ(config::engineParametersYaml(*again), written) << name;
  }
}

TEST(EngineLoader, NonDefaultValuesOfEveryKindSurviveWritingAndReading) {
  EngineParameters p;
  p.preview.ql(1, 1) = 250.0;
  p.preview.qe = 0.4;
  p.preview.discretization = LipmDiscretization::kEuler;
  p.modifier.mmax = {0.2, 0.1};
  p.modifier.enabled = false;
  p.walking.step_duration = 0.3;
  p.swing.height_fractions = {0.1, 0.2, 1.0, 0.3, 0.2};
  p.sensors.tilt_source = TiltSource::kSupportSole;
  p.sensors.com_source = ComSource::kKinematics;
  p.sensors.com_filter_time = 1.0 / 3.0;  // needs every digit
  p.feedback = FeedbackStructure::kVelocity;
  p.com_iterations = 3;
  auto read = config::parseEngineParameters(config::engineParametersYaml(p));
  ASSERT_TRUE(read) << read.error().message();
  EXPECT_EQ(read->preview.ql, p.preview.ql);
  EXPECT_EQ(read->preview.qe, 0.4);
  EXPECT_EQ(read->preview.discretization, LipmDiscretization::kEuler);
  EXPECT_EQ(read->modifier.mmax, p.modifier.mmax);
  EXPECT_FALSE(read->modifier.enabled);
  EXPECT_EQ(read->walking.step_duration, 0.3);
  EXPECT_EQ(read->swing.height_fractions, p.swing.height_fractions);
  EXPECT_EQ(read->sensors.tilt_source, TiltSource::kSupportSole);
  EXPECT_EQ(read->sensors.com_source, ComSource::kKinematics);
  EXPECT_EQ(read->sensors.com_filter_time, 1.0 / 3.0);
  EXPECT_EQ(read->feedback, FeedbackStructure::kVelocity);
  EXPECT_EQ(read->com_iterations, 3);
}

// Every declared key as the file spells it, with a value its range refuses.
struct RefusedValues {
  struct Case {
    std::string section;  // the part ("preview")
    std::string key;      // the key in the file ("ql")
    std::string value;    // a value outside the declared range
    std::string refused;  // what the error may name: the key, or a list's entry ("ql[2]")
  };
  template <class F>
  void section(std::string_view key, std::string_view, F&& visit_fields) {
    current = std::string(key);
    visit_fields();
  }
  static std::string outside(const Range& r, bool integer) {
    if (std::isfinite(r.hi)) return std::to_string(static_cast<long long>(std::floor(r.hi)) + 1);
    if (std::isfinite(r.lo)) return std::to_string(static_cast<long long>(std::ceil(r.lo)) - 1);
    return integer ? "0.5" : "nan";
  }
  void number(const Field& f, double&) { add(f.key, outside(f.range, false)); }
  void integer(const Field& f, int&) { add(f.key, outside(f.range, true)); }
  void numbers(const Field& f, Numbers v) {
    std::string list = "[";
    for (int i = 0; i < v.size; ++i) list += i + 1 < v.size ? "0.5, " : outside(f.range, false);
    add(f.key, list + "]", std::string(f.key) + "[" + std::to_string(v.size - 1) + "]");
  }
  void flag(std::string_view key, std::string_view, bool&) { add(key, "maybe"); }
  template <class E, std::size_t N>
  void choice(std::string_view key, std::string_view, E&, const std::array<std::string_view, N>&) {
    add(key, "none_of_them");
  }
  void add(std::string_view key, const std::string& value, std::string refused = {}) {
    if (refused.empty()) refused = key;
    cases.push_back({current, std::string(key), value, refused});
  }
  std::string current;
  std::vector<Case> cases;
};

TEST(EngineLoader, EveryDeclaredKeyIsRefusedUnderItsOwnName) {
  EngineParameters p;
  RefusedValues refused;
  visit(p, refused);
  EXPECT_GE(refused.cases.size(), 84u);  // every key of data/engine/default.yaml
  for (const auto& c : refused.cases) {
    const std::string yaml = c.section + ":\n  " + c.key + ": " + c.value + "\n";
    auto result = config::parseEngineParameters(yaml, "test.yaml");
    ASSERT_FALSE(result) << yaml;
    // A list's entry by its index; a matrix's diagonal (preview.ql, ro) by the whole matrix.
    const std::string& named = result.error().parameter;
    EXPECT_TRUE(named == c.section + "." + c.refused || named == c.section + "." + c.key)
        << yaml << result.error().message();
  }
}

TEST(EngineLoader, AValidationErrorNamesTheLineOfItsKey) {
  EXPECT_EQ(messageOf("preview:\n  g: 9.8\n  zc: 0\n"),
            "preview.zc = 0 (test.yaml line 3): must be finite and > 0 (m)");
}

TEST(EngineLoader, TheParameterDocsHoldTheGeneratedTables) {
  const std::string docs = fileText(RSTEP_SOURCE_DIR "/docs/parameters.md");
  EXPECT_NE(docs.find(config::engineParametersMarkdown()), std::string::npos)
      << "regenerate the tables of docs/parameters.md: rstep config --markdown";
}

}  // namespace
}  // namespace rstep
