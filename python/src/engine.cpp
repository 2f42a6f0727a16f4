// The core through Python: gains(), PreviewController, the SensorFrame and WalkRequest the
// engine reads, and WalkingEngine with its signals as a dict.
#include "engine.hpp"

#include <pybind11/numpy.h>

#include <array>
#include <span>
#include <vector>

#include "bindings.hpp"
#include "parameter_dicts.hpp"
#include "rstep/core/control/preview_controller.hpp"
#include "rstep/core/control/preview_gains.hpp"

namespace rstep::python {
namespace {

py::dict gainsDict(const PreviewGains& g) {
  py::dict d;
  // The keys of `rstep gains`' JSON, then what it leaves out.
  d["Gi"] = g.gi;
  d["Gx"] = py::cast(Eigen::Vector3d(g.gx.transpose()));
  d["Gd"] = py::cast(g.gd);
  d["L"] = py::cast(g.l);
  d["Ge"] = py::cast(Eigen::MatrixXd(g.ge_table));  // row t0 - 2 is Ge(t0)
  d["residual"] = g.residual;
  d["spectral_radius"] = g.spectral_radius;
  d["observer_residual"] = g.observer_residual;
  d["observer_spectral_radius"] = g.observer_spectral_radius;
  d["parameters"] = declaredDict(g.parameters);
  d["L_velocity"] = py::cast(g.l_velocity);
  d["P"] = py::cast(g.p);
  return d;
}

py::dict axisFrameDict(const AxisFrame& a) {
  py::dict d;
  d["frame"] = a.frame;
  d["observed"] = py::cast(a.observed);
  d["error"] = py::cast(a.error);
  d["u"] = a.u;
  d["next"] = py::cast(a.next);
  d["reference_zmp"] = a.reference_zmp;
  d["integrated_error"] = a.integrated_error;
  return d;
}

py::dict modificationDict(const Modification& m) {
  py::dict d;
  d["step_id"] = m.step_id;
  d["step_index"] = m.step_index;
  d["axis"] = m.axis;
  d["t0"] = m.t0;
  d["from_frame"] = m.from_frame;
  d["amount"] = m.amount;
  return d;
}

/// The controller and the steps Algorithm 1 sees (storage for step()'s span).
struct Controller {
  PreviewController controller;
  std::vector<PlannedStep> steps;
};

Controller makeController(const py::object& preview, const py::object& step_modifier) {
  const auto p = preview.is_none()
                     ? PreviewParameters{}
                     : readDeclared<PreviewParameters>(preview.cast<py::dict>(), "preview");
  const auto m = step_modifier.is_none() ? StepModifierParameters{}
                                         : readDeclared<StepModifierParameters>(
                                               step_modifier.cast<py::dict>(), "step_modifier");
  return {valueOr(PreviewController::create(p, m)), {}};
}

py::dict controllerStep(Controller& c, const std::optional<Eigen::Vector2d>& com,
                        const std::optional<Eigen::Vector2d>& zmp,
                        const std::optional<Eigen::Vector2d>& com_velocity,
                        const std::vector<std::pair<std::int64_t, std::int64_t>>& steps) {
  if (com.has_value() != zmp.has_value()) {
    throw py::value_error("com, zmp: give both (a measurement) or neither (open loop)");
  }
  std::array<AxisMeasurement, 2> measurement{};
  for (int i = 0; i < 2 && com; ++i) {
    measurement[static_cast<std::size_t>(i)] = {
        (*com)(i), (*zmp)(i), com_velocity ? (*com_velocity)(i) : 0.0, com_velocity.has_value()};
  }
  c.steps.clear();
  for (const auto& [id, begin] : steps) c.steps.push_back({id, begin, {false, false}});
  ControllerFrame out;
  c.controller.step(com ? &measurement : nullptr, c.steps, out);
  py::dict d;
  d["x"] = axisFrameDict(out.axes[0]);
  d["y"] = axisFrameDict(out.axes[1]);
  py::list modifications;
  for (int i = 0; i < out.decision.count; ++i) {
    modifications.append(modificationDict(out.decision.items[static_cast<std::size_t>(i)]));
  }
  d["modifications"] = modifications;
  d["status"] = out.status;
  return d;
}

constexpr std::array<const char*, 4> kWalkStateNames{"standing", "starting", "walking", "stopping"};
constexpr std::array<const char*, 3> kPhaseNames{"standing", "double_support", "single_support"};
constexpr std::array<const char*, 2> kSideNames{"left", "right"};
constexpr std::array<const char*, 3> kFallCauseNames{"none", "tilt", "com_outside"};

py::dict footDict(const FootPose& f) {
  py::dict d;
  d["position_world"] = py::cast(f.position_world);
  d["yaw_world"] = f.yaw_world;
  return d;
}

py::array_t<double> sensorFsr(const SensorFrame& s) {
  py::array_t<double> a({2, 4});
  auto r = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < 2; ++i) {
    for (py::ssize_t j = 0; j < 4; ++j) r(i, j) = s.fsr_force[std::size_t(i)][std::size_t(j)];
  }
  return a;
}

}  // namespace

py::dict signalsDict(const EngineSignals& s) {
  py::dict d;
  d["frame"] = s.frame;
  d["time"] = s.time;
  d["state"] = kWalkStateNames[static_cast<std::size_t>(s.state)];
  d["phase"] = kPhaseNames[static_cast<std::size_t>(s.phase)];
  d["support"] = kSideNames[index(s.support)];
  d["commanded_speed"] = py::cast(s.commanded_speed);
  d["zmp_reference"] = py::cast(s.zmp_reference);
  d["zmp_observed"] = py::cast(s.zmp_observed);
  d["zmp_command"] = py::cast(s.zmp_command);
  d["zmp_rate"] = py::cast(s.zmp_rate);
  d["zmp_measured"] = py::cast(s.zmp_measured);
  d["com_observed"] = py::cast(s.com_observed);
  d["com_velocity_observed"] = py::cast(s.com_velocity_observed);
  d["com_measured"] = py::cast(s.com_measured);
  d["com_velocity_measured"] = py::cast(s.com_velocity_measured);
  d["com_target"] = py::cast(s.com_target);
  d["com_target_velocity"] = py::cast(s.com_target_velocity);
  Eigen::Matrix<double, 2, 3> error;
  error.row(0) = s.observer_error[0].transpose();
  error.row(1) = s.observer_error[1].transpose();
  d["observer_error"] = py::cast(Eigen::MatrixXd(error));  // rows x, y; columns c, c', p
  d["integrated_error"] = py::cast(s.integrated_error);
  d["zmp_held"] = py::make_tuple(s.zmp_held[0], s.zmp_held[1]);
  d["measurement_used"] = s.measurement_used;
  d["foot"] = py::make_tuple(footDict(s.foot[0]), footDict(s.foot[1]));
  d["swing_target"] = footDict(s.swing_target);
  d["body_angle"] = py::cast(s.body_angle);
  d["landed_foot_angle"] = py::cast(s.landed_foot_angle);
  d["torso_position"] = py::cast(s.torso_position);
  d["torso_yaw"] = s.torso_yaw;
  d["com_in_torso"] = py::cast(s.com_in_torso);
  py::list modifications;
  for (int i = 0; i < s.modification_count; ++i) {
    const AppliedModification& a = s.modifications[static_cast<std::size_t>(i)];
    py::dict m = modificationDict(a.decided);
    m["applied"] = a.applied;
    m["veto"] = a.veto;
    modifications.append(m);
  }
  d["modifications"] = modifications;
  d["modified_steps"] = s.modified_steps;
  d["clamped_joints"] = py::make_tuple(s.clamped_joints[0], s.clamped_joints[1]);
  d["fall"] = kFallCauseNames[static_cast<std::size_t>(s.fall)];
  d["fall_time"] = s.fall_time;
  d["controller_status"] = s.controller_status;
  d["sensor_flags"] = s.sensor_flags;
  d["flags"] = s.flags;
  return d;
}

Engine makeEngine(const py::object& robot, const py::object& parameters) {
  RobotDescription description = robotFrom(robot);
  const EngineParameters p = engineParametersFrom(parameters);
  WalkingEngine engine = valueOr(WalkingEngine::create(description, p));
  return {std::move(description), std::move(engine)};
}

void bindEngine(py::module_& m) {
  std::vector<std::string> joints(kJointNames.begin(), kJointNames.end());
  m.attr("JOINT_NAMES") = py::tuple(py::cast(joints));

  m.def(
      "gains",
      [](const py::kwargs& parameters) {
        const PreviewParameters p = previewParametersFrom(parameters);
        return gainsDict(valueOr(computePreviewGains(p)));
      },
      "Every gain of the preview controller, observer and step modification (`rstep gains`) for "
      "the preview parameters given as keywords (g, zc, dt, preview, qe, qx, r, ql, ro, rv, "
      "discretization).");

  py::class_<Controller>(m, "PreviewController",
                         "The 2D ZMP preview controller with observer and Algorithm 1.")
      .def(py::init(&makeController), py::arg("preview") = py::none(),
           py::arg("step_modifier") = py::none(),
           "preview, step_modifier: dicts of the parameter file's preview and step_modifier "
           "keys (None: the defaults).")
      .def(
          "reset",
          [](Controller& c, const Eigen::Vector3d& x, const Eigen::Vector3d& y,
             std::int64_t frame) { c.controller.reset(x, y, frame); },
          py::arg("state_x") = Eigen::Vector3d::Zero().eval(),
          py::arg("state_y") = Eigen::Vector3d::Zero().eval(), py::arg("frame") = 0,
          "Observed states (c, c', p) per axis; the next frame to run.")
      .def(
          "push_reference",
          [](Controller& c, double x, double y) { return c.controller.pushReference(x, y); },
          py::arg("zmp_x"), py::arg("zmp_y"),
          "Appends the reference ZMP of the next frame not yet buffered; False when full.")
      .def_property_readonly("preview_ready",
                             [](const Controller& c) { return c.controller.previewReady(); })
      .def_property_readonly("gains",
                             [](const Controller& c) { return gainsDict(c.controller.gains()); })
      .def("step", &controllerStep, py::arg("com") = py::none(), py::arg("zmp") = py::none(),
           py::arg("com_velocity") = py::none(),
           py::arg("steps") = std::vector<std::pair<std::int64_t, std::int64_t>>{},
           "One frame: measured com and zmp (x, y) or neither (open loop), the next steps as "
           "(id, begin_frame); returns the frame's signals per axis and the modifications.");

  py::class_<WalkRequest>(m, "WalkRequest", "The speed request, robot frame.")
      .def(py::init([](double vx, double vy, double vtheta, bool walk) {
             return WalkRequest{vx, vy, vtheta, walk};
           }),
           py::arg("vx") = 0.0, py::arg("vy") = 0.0, py::arg("vtheta") = 0.0,
           py::arg("walk") = true)
      .def_readwrite("vx", &WalkRequest::vx)
      .def_readwrite("vy", &WalkRequest::vy)
      .def_readwrite("vtheta", &WalkRequest::vtheta)
      .def_readwrite("walk", &WalkRequest::walk);

  py::class_<SensorFrame>(m, "SensorFrame", "What the robot's sensors report in one frame.")
      .def(py::init<>())
      .def_property(
          "joint_angles", [](const SensorFrame& s) { return array(s.joint_angles); },
          [](SensorFrame& s, const JointAngles& a) { s.joint_angles = a; })
      .def_readwrite("body_angle", &SensorFrame::body_angle)
      .def_readwrite("gyro_torso", &SensorFrame::gyro_torso)
      .def_readwrite("accelerometer_torso", &SensorFrame::accelerometer_torso)
      .def_property("fsr_force", &sensorFsr,
                    [](SensorFrame& s, const Eigen::Matrix<double, 2, 4>& f) {
                      for (int i = 0; i < 2; ++i) {
                        for (int j = 0; j < 4; ++j)
                          s.fsr_force[std::size_t(i)][std::size_t(j)] = f(i, j);
                      }
                    })
      .def_readwrite("timestamp", &SensorFrame::timestamp);

  py::class_<Engine>(m, "WalkingEngine", "The walking engine: one step() per control frame.")
      .def(py::init(&makeEngine), py::arg("robot") = py::none(), py::arg("parameters") = py::none(),
           "robot: None (the shipped Nao) or a description file; parameters: None (the "
           "library's defaults), a parameter file or a dict of its keys.")
      .def(
          "reset",
          [](Engine& e, double x, double y, double yaw) {
            e.engine.reset(Pose2{x, y, yaw});
          },
          py::arg("x") = 0.0, py::arg("y") = 0.0, py::arg("yaw") = 0.0,
          "Back to standing with the feet's centre at (x, y, yaw), world frame.")
      .def(
          "step",
          [](Engine& e, const WalkRequest& request, const SensorFrame& sensors) {
            return array(e.engine.step(request, sensors).angles);
          },
          py::arg("request"), py::arg("sensors"),
          "One control frame; the joint angles to command (by JOINT_NAMES) [rad].")
      .def(
          "step",
          [](Engine& e, const Eigen::Vector3d& speed, const SensorFrame& sensors) {
            return array(e.engine.step({speed.x(), speed.y(), speed.z(), true}, sensors).angles);
          },
          py::arg("speed"), py::arg("sensors"), "The same with a speed (vx, vy, vtheta).")
      .def("signals", [](const Engine& e) { return signalsDict(e.engine.signals()); })
      .def_property_readonly("flags", [](const Engine& e) { return e.engine.command().flags; })
      .def("standing_pose", [](const Engine& e) { return array(e.engine.standingPose()); })
      .def("parameters",
           [](const Engine& e) { return engineParametersDict(e.engine.parameters()); })
      .def(
          "set_reactive_stepping",
          [](Engine& e, bool enabled) { e.engine.setReactiveStepping(enabled); },
          py::arg("enabled"))
      .def_property_readonly(
          "gains", [](const Engine& e) { return gainsDict(e.engine.controller().gains()); });
}

}  // namespace rstep::python
