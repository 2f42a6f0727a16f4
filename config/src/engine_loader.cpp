#include "rstep/config/engine_loader.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "yaml_reader.hpp"

namespace rstep::config {
namespace {

using detail::Failure;
using detail::MapReader;
using detail::Source;

template <class F>
void part(MapReader& root, std::string_view key, F&& read) {
  if (auto m = root.optionalMap(key)) {
    read(*m);
    m->finish();
  }
}

EngineParameters readEngine(MapReader root) {
  EngineParameters p;
  part(root, "preview", [&](MapReader& m) {
    PreviewParameters& q = p.preview;
    m.set("g", "m/s^2", q.g);
    m.set("zc", "m", q.zc);
    m.set("dt", "s", q.dt);
    m.set("preview", "frames", q.preview);
    m.set("qe", "-", q.qe);
    m.set("qx", "-", q.qx);
    m.set("r", "-", q.r);
    Eigen::Vector3d ql = q.ql.diagonal();
    m.set("ql", "diagonal of Ql", ql);
    q.ql = ql.asDiagonal();
    Eigen::Vector2d ro = q.ro.diagonal();
    m.set("ro", "diagonal of RO", ro);
    q.ro = ro.asDiagonal();
    m.set("rv", "-", q.rv);
    const int d = m.choice("discretization", {"euler", "exact"});
    if (d >= 0) q.discretization = d == 0 ? LipmDiscretization::kEuler : LipmDiscretization::kExact;
  });
  part(root, "step_modifier", [&](MapReader& m) {
    StepModifierParameters& q = p.modifier;
    m.set("enabled", q.enabled);
    m.set("kmax", "steps", q.kmax);
    m.set("mmax", "m", q.mmax);
    m.set("min_lead", "frames", q.min_lead);
    m.set("max_lead", "frames", q.max_lead);
    m.set("dead_band", "m", q.dead_band);
  });
  part(root, "walking", [&](MapReader& m) {
    WalkingParameters& w = p.walking;
    m.set("frame_period", "s", w.frame_period);
    m.set("step_duration", "s", w.step_duration);
    m.set("double_support_ratio", "-", w.double_support_ratio);
    m.set("start_duration", "s", w.start_duration);
    m.set("stop_duration", "s", w.stop_duration);
    m.set("lateral_distance", "m", w.lateral_distance);
    m.set("min_lateral_distance", "m", w.min_lateral_distance);
    m.set("reach_x_min", "m", w.reach_x_min);
    m.set("reach_x_max", "m", w.reach_x_max);
    m.set("reach_y_max", "m", w.reach_y_max);
    m.set("reach_yaw_max", "rad", w.reach_yaw_max);
    m.set("step_height", "m", w.step_height);
    m.set("max_speed_forward", "m/s", w.max_speed_forward);
    m.set("max_speed_backward", "m/s", w.max_speed_backward);
    m.set("max_speed_sideways", "m/s", w.max_speed_sideways);
    m.set("max_speed_turn", "rad/s", w.max_speed_turn);
    m.set("max_accel_forward", "m/s^2", w.max_accel_forward);
    m.set("max_accel_sideways", "m/s^2", w.max_accel_sideways);
    m.set("max_accel_turn", "rad/s^2", w.max_accel_turn);
    m.set("request_time_constant", "s", w.request_time_constant);
    m.set("zmp_margin", "m", w.zmp_margin);
    m.set("zmp_x_offset", "m", w.zmp_x_offset);
    m.set("zmp_x_travel_max", "m", w.zmp_x_travel_max);
    m.set("zmp_y_transfer", "m", w.zmp_y_transfer);
    m.set("zmp_y_peak", "m", w.zmp_y_peak);
    m.set("veto_margin", "m", w.veto_margin);
  });
  part(root, "swing", [&](MapReader& m) {
    SwingParameters& s = p.swing;
    Eigen::Matrix<double, 5, 1> f =
        Eigen::Map<Eigen::Matrix<double, 5, 1>>(s.forward_fractions.data());
    m.set("forward_fractions", "-", f);
    for (int i = 0; i < 5; ++i) s.forward_fractions[static_cast<std::size_t>(i)] = f(i);
    Eigen::Matrix<double, 5, 1> h =
        Eigen::Map<Eigen::Matrix<double, 5, 1>>(s.height_fractions.data());
    m.set("height_fractions", "-", h);
    for (int i = 0; i < 5; ++i) s.height_fractions[static_cast<std::size_t>(i)] = h(i);
    m.set("apex_is_step_height", s.apex_is_step_height);
    m.set("ramp_fraction", "-", s.ramp_fraction);
  });
  part(root, "orientation", [&](MapReader& m) {
    m.set("gamma1", "-", p.orientation.gamma1);
    m.set("gamma2", "m/rad", p.orientation.gamma2);
  });
  part(root, "sensors", [&](MapReader& m) {
    SensorParameters& s = p.sensors;
    m.set("delay_frames", "frames", s.delay_frames);
    const int pivot = m.choice("pivot", {"support_foot", "under_com"});
    if (pivot >= 0) s.pivot = pivot == 0 ? ComPivot::kSupportFoot : ComPivot::kUnderCom;
    const int tilt = m.choice("tilt_source", {"torso", "support_sole"});
    if (tilt >= 0) s.tilt_source = tilt == 0 ? TiltSource::kTorso : TiltSource::kSupportSole;
    m.set("com_filter_time", "s", s.com_filter_time);
    m.set("zmp_filter_time", "s", s.zmp_filter_time);
    m.set("velocity_filter_time", "s", s.velocity_filter_time);
    m.set("control_period", "s", s.control_period);
    m.set("max_joint_angle", "rad", s.max_joint_angle);
    m.set("max_body_angle", "rad", s.max_body_angle);
    m.set("max_hold_frames", "frames", s.max_hold_frames);
    m.set("max_angular_velocity", "rad/s", s.max_angular_velocity);
    m.set("max_acceleration", "m/s^2", s.max_acceleration);
    m.set("max_fsr_force", "N", s.max_fsr_force);
    m.set("min_foot_load", "N", s.min_foot_load);
  });
  part(root, "arms", [&](MapReader& m) {
    ArmParameters& a = p.arms;
    m.set("shoulder_pitch", "rad", a.shoulder_pitch);
    m.set("shoulder_roll", "rad", a.shoulder_roll);
    m.set("elbow_yaw", "rad", a.elbow_yaw);
    m.set("elbow_roll", "rad", a.elbow_roll);
    m.set("wrist_yaw", "rad", a.wrist_yaw);
    m.set("swing_gain", "rad/m", a.swing_gain);
  });
  part(root, "fall", [&](MapReader& m) {
    m.set("enabled", p.fall.enabled);
    m.set("max_tilt", "rad", p.fall.max_tilt);
    m.set("max_com_distance", "m", p.fall.max_com_distance);
  });
  part(root, "engine", [&](MapReader& m) {
    m.set("observer_feedback", p.observer_feedback);
    m.set("orientation_control", p.orientation_control);
    m.set("ik_veto", p.ik_veto);
    m.set("saturate_observed_zmp", p.saturate_observed_zmp);
    const int windup = m.choice("anti_windup", {"none", "held_error", "freeze"});
    if (windup >= 0) p.anti_windup = static_cast<AntiWindup>(windup);
    const int adjustment = m.choice("step_adjustment", {"algorithm1", "capture_point"});
    if (adjustment >= 0) p.step_adjustment = static_cast<StepAdjustment>(adjustment);
    const int feedback = m.choice("feedback", {"paper", "authors", "velocity"});
    if (feedback >= 0) p.feedback = static_cast<FeedbackStructure>(feedback);
    m.set("authors_zmp_ratio", "-", p.authors_zmp_ratio);
    m.set("com_iterations", "passes", p.com_iterations);
    m.set("torso_pitch", "rad", p.torso_pitch);
    m.set("horizon_margin", "frames", p.horizon_margin);
    m.set("modified_step_threshold", "m", p.modified_step_threshold);
  });
  root.finish();
  return p;
}

}  // namespace

Expected<EngineParameters> parseEngineParameters(std::string_view yaml, std::string_view source) {
  const Source src(source);
  YAML::Node root;
  if (auto e = detail::loadYaml(yaml, source, root)) return *e;
  try {
    if (root.IsNull()) return EngineParameters{};  // an empty file: every default
    EngineParameters parameters = readEngine(MapReader(src, root, ""));
    if (auto e = validate(parameters)) return *e;
    return parameters;
  } catch (const Failure& failure) {
    return failure.error;
  } catch (const YAML::Exception& e) {
    return Error{"file", std::string(source),
                 "could not be read as engine parameters (" + e.msg + ")"};
  }
}

Expected<EngineParameters> loadEngineParameters(const std::filesystem::path& path) {
  auto text = detail::readTextFile(path);
  if (!text) return text.error();
  return parseEngineParameters(*text, path.string());
}

}  // namespace rstep::config
