// The plants through Python: the 3D-LIPM robot (sim::LipmRobot) and, when built, the Nao in
// MuJoCo (mujoco::NaoSimulation), each stepped by the caller beside a WalkingEngine.
#include <pybind11/numpy.h>

#include <string>
#include <tuple>
#include <vector>

#include "bindings.hpp"
#include "engine.hpp"
#include "rstep/sim/lipm_robot.hpp"
#ifdef RSTEP_HAVE_MUJOCO
#include "rstep/mujoco/simulation.hpp"
#endif

namespace rstep::python {
namespace {

sim::FallCriterion fallCriterion(const std::string& name) {
  if (name == "zmp") return sim::FallCriterion::kZmp;
  if (name == "capture_point") return sim::FallCriterion::kCapturePoint;
  if (name == "either") return sim::FallCriterion::kEither;
  throw py::value_error("fall_criterion = '" + name +
                        "': must be one of zmp, capture_point, either");
}

/// The LIPM robot of runLipmWalk (`rstep walk --plant lipm`): the engine's g, zc, dt, the
/// robot's mass and feet, the capture-point fall test.
sim::LipmRobot makeLipmRobot(const Engine& engine, const std::vector<std::vector<double>>& pushes,
                             std::uint64_t seed, const Eigen::Vector2d& com_noise,
                             const Eigen::Vector2d& zmp_noise, const Eigen::Vector2d& gyro_noise,
                             std::optional<int> delay_frames, const std::string& fall_criterion,
                             bool saturate_zmp) {
  const EngineParameters& parameters = engine.engine.parameters();
  sim::LipmPlantParameters plant = sim::plantFor(parameters, engine.description);
  plant.seed = seed;
  plant.com_noise_std = com_noise;
  plant.zmp_noise_std = zmp_noise;
  plant.gyro_noise_std = gyro_noise;
  if (delay_frames) plant.delay_frames = *delay_frames;
  plant.fall_criterion = fallCriterion(fall_criterion);
  std::vector<sim::Push> list;
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    list.push_back(forcePulse(pushes[i], 0.1, static_cast<int>(i)));
  }
  return valueOr(sim::LipmRobot::create(plant, engine.description.feet, list,
                                        parameters.sensors.pivot, saturate_zmp));
}

#ifdef RSTEP_HAVE_MUJOCO
mujoco::NaoSimulation makeNaoSimulation(const py::object& robot, const std::string& profile,
                                        std::uint64_t seed, std::optional<int> delay_frames,
                                        const std::vector<std::vector<double>>& pushes) {
  mujoco::SimulationOptions options =
      mujoco::profileOptions(valueOr(mujoco::parseRobotProfile(profile)));
  options.seed = seed;
  if (delay_frames) options.delay_frames = *delay_frames;
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const sim::Push p = forcePulse(pushes[i], 0.1, static_cast<int>(i));
    options.pushes.push_back({p.time, Eigen::Vector3d(p.value.x(), p.value.y(), 0.0), p.duration});
  }
  return valueOr(mujoco::NaoSimulation::create(robotFrom(robot), options));
}
#endif

}  // namespace

sim::Push forcePulse(const std::vector<double>& push, double default_duration, int index) {
  if (push.size() != 3 && push.size() != 4) {
    throw py::value_error("pushes[" + std::to_string(index) +
                          "]: must be (time, fx, fy) or (time, fx, fy, duration) (s, N, N, s)");
  }
  const sim::Push pulse{sim::PushKind::kForce,
                        push[0],
                        {push[1], push[2]},
                        push.size() == 4 ? push[3] : default_duration};
  raiseIf(sim::validate(pulse, index));
  return pulse;
}

void bindPlants(py::module_& m) {
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  py::class_<sim::LipmRobot>(m, "LipmRobot",
                             "The 3D-LIPM robot with sensors: reset(engine), then per frame "
                             "engine.step(request, robot.sensors()) and robot.advance(engine).")
      .def(py::init(&makeLipmRobot), py::arg("engine"),
           py::arg("pushes") = std::vector<std::vector<double>>{}, py::arg("seed") = 1,
           py::arg("com_noise") = zero, py::arg("zmp_noise") = zero, py::arg("gyro_noise") = zero,
           py::arg("delay_frames") = py::none(), py::arg("fall_criterion") = "capture_point",
           py::arg("saturate_zmp") = true,
           "engine: the WalkingEngine it walks with (g, zc, dt, feet, mass); pushes: force "
           "pulses (time, fx, fy[, duration]) [s, N, N, s], world frame; noise std (x, y) [m], "
           "gyro (roll, pitch) [rad/s]; delay_frames: None is the engine's sensors.delay_frames.")
      .def(
          "reset", [](sim::LipmRobot& r, const Engine& e) { r.reset(e.engine); }, py::arg("engine"),
          "Starts from an engine that was just reset.")
      .def(
          "advance", [](sim::LipmRobot& r, const Engine& e) { r.advance(e.engine); },
          py::arg("engine"), "One control period with the engine's output of this frame.")
      .def("sensors", &sim::LipmRobot::sensors, "What the robot's sensors report now.")
      .def(
          "add_push",
          [](sim::LipmRobot& r, double time, double fx, double fy, double duration) {
            const sim::Push push = forcePulse({time, fx, fy, duration}, duration, 0);
            if (!r.plant().addPush(push)) {
              throw py::value_error("push: the list is full or the time has passed");
            }
          },
          py::arg("time"), py::arg("fx"), py::arg("fy"), py::arg("duration") = 0.1)
      .def_property_readonly("time", [](const sim::LipmRobot& r) { return r.plant().time(); })
      .def_property_readonly("com", [](const sim::LipmRobot& r) { return r.plant().com(); })
      .def_property_readonly("com_velocity",
                             [](const sim::LipmRobot& r) { return r.plant().comVelocity(); })
      .def_property_readonly("zmp", [](const sim::LipmRobot& r) { return r.plant().zmp(); })
      .def_property_readonly("capture_point",
                             [](const sim::LipmRobot& r) { return r.plant().capturePoint(); })
      .def_property_readonly("fell", [](const sim::LipmRobot& r) { return r.plant().fell(); })
      .def_property_readonly("fall_time",
                             [](const sim::LipmRobot& r) { return r.plant().fallTime(); })
      .def_property_readonly(
          "fall_reason",
          [](const sim::LipmRobot& r) { return std::string(sim::name(r.plant().fallReason())); })
      .def_property_readonly("support_polygon", [](const sim::LipmRobot& r) {
        const auto polygon = r.supportPolygon();
        Eigen::MatrixX2d vertices(static_cast<Eigen::Index>(polygon.size()), 2);
        for (std::size_t i = 0; i < polygon.size(); ++i) {
          vertices.row(static_cast<Eigen::Index>(i)) = polygon[i].transpose();
        }
        return vertices;
      });

#ifdef RSTEP_HAVE_MUJOCO
  using mujoco::NaoSimulation;
  m.attr("HAVE_MUJOCO") = true;
  py::class_<NaoSimulation>(m, "NaoSimulation",
                            "The Nao in MuJoCo: reset(engine.standing_pose()), then per frame "
                            "sim.step(engine.step(request, sim.sensors())).")
      .def(py::init(&makeNaoSimulation), py::arg("robot") = py::none(),
           py::arg("profile") = "stiff", py::arg("seed") = 1, py::arg("delay_frames") = py::none(),
           py::arg("pushes") = std::vector<std::vector<double>>{},
           "profile: stiff, real_nao or simrobot2016; delay_frames: None is the profile's; "
           "pushes: force pulses on the torso (time, fx, fy[, duration]).")
      .def("reset", &NaoSimulation::reset, py::arg("joint_angles"),
           py::call_guard<py::gil_scoped_release>())
      .def("step", &NaoSimulation::step, py::arg("command"),
           py::call_guard<py::gil_scoped_release>(), "One control period with the command.")
      .def("sensors", &NaoSimulation::sensors, "The sensors, delay_frames periods old.")
      .def(
          "add_push",
          [](NaoSimulation& s, double start, double fx, double fy, double duration) {
            raiseIf(s.addPush({start, Eigen::Vector3d(fx, fy, 0.0), duration}));
          },
          py::arg("start"), py::arg("fx"), py::arg("fy"), py::arg("duration") = 0.1)
      .def_property_readonly("time", &NaoSimulation::time)
      .def_property_readonly("com", &NaoSimulation::comWorld)
      .def_property_readonly("com_velocity", &NaoSimulation::comVelocityWorld)
      .def_property_readonly("torso_tilt", &NaoSimulation::torsoTilt)
      .def_property_readonly("joint_angles",
                             [](const NaoSimulation& s) { return array(s.jointAngles()); })
      .def_property_readonly("sole_force", [](const NaoSimulation& s) { return s.soleForce(); })
      .def_property_readonly("fallen", &NaoSimulation::fallen)
      .def_property_readonly("fall_time", &NaoSimulation::fallTime)
      .def_property_readonly(
          "fall_reason",
          [](const NaoSimulation& s) { return std::string(mujoco::name(s.fallReason())); })
      .def_property_readonly("fall_body", &NaoSimulation::fallBody);
#else
  m.attr("HAVE_MUJOCO") = false;
#endif
}

}  // namespace rstep::python
