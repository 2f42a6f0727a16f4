"""WalkingEngine, LipmRobot and PreviewController driven frame by frame from Python."""

import numpy as np
import pytest

import rstep


def walk_by_hand(duration, speed=(0.1, 0.0, 0.0), start=0.5, pushes=(), parameters=None):
    """The loop of `rstep walk --plant lipm` written with the bindings."""
    engine = rstep.WalkingEngine(parameters=parameters)
    robot = rstep.LipmRobot(engine, pushes=list(pushes))
    robot.reset(engine)
    dt = engine.parameters()["preview"]["dt"]
    angles, signals = [], []
    for k in range(round(duration / dt)):
        t = k * dt
        request = rstep.WalkRequest(*speed, walk=True) if t >= start else rstep.WalkRequest(walk=False)
        angles.append(engine.step(request, robot.sensors()))
        robot.advance(engine)
        signals.append(engine.signals())
    return engine, robot, np.array(angles), signals


def test_a_loop_in_python_is_the_library_walk():
    push = (1.5, 20.0, 0.0, 0.1)
    # rstep walk's sensor delay: none (the plant's and the one the engine compensates).
    engine, robot, angles, signals = walk_by_hand(3.0, pushes=[push],
                                                  parameters={"sensors": {"delay_frames": 0}})
    log = rstep.walk(duration=3.0, pushes=[push])["log"]
    assert angles.shape == (300, len(rstep.JOINT_NAMES))
    for j, name in enumerate(rstep.JOINT_NAMES):
        np.testing.assert_array_equal(angles[:, j], log["q_" + name], err_msg=name)
    np.testing.assert_array_equal([s["com_observed"][0] for s in signals], log["com_obs_x"])
    assert signals[-1]["state"] == "walking"
    assert not robot.fell


def test_signals_and_sensors():
    engine = rstep.WalkingEngine()
    robot = rstep.LipmRobot(engine)
    robot.reset(engine)
    sensors = robot.sensors()
    assert sensors.joint_angles.shape == (26,)
    assert sensors.fsr_force.shape == (2, 4)
    np.testing.assert_allclose(sensors.joint_angles, engine.standing_pose())
    engine.step((0.1, 0.0, 0.0), sensors)
    s = engine.signals()
    assert s["frame"] == 0 and s["support"] in ("left", "right")
    assert s["observer_error"].shape == (2, 3)
    assert robot.support_polygon.shape[1] == 2
    frame = rstep.SensorFrame()
    frame.body_angle = [0.01, -0.02]
    np.testing.assert_array_equal(frame.body_angle, [0.01, -0.02])


def test_the_engine_refuses_bad_parameters_by_name(source_dir):
    with pytest.raises(ValueError, match=r"^preview\.zc = 0: must be finite and > 0 \(m\)"):
        rstep.WalkingEngine(parameters={"preview": {"zc": 0.0}})
    with pytest.raises(ValueError, match=r"^engine\.nonsense = \(unknown key\)"):
        rstep.WalkingEngine(parameters={"engine": {"nonsense": 1}})
    with pytest.raises(ValueError, match=r"^file = "):
        rstep.WalkingEngine(robot=source_dir / "no_such_robot.yaml")
    engine = rstep.WalkingEngine(parameters=source_dir / "data" / "engine" / "default.yaml")
    assert engine.parameters() == rstep.default_parameters()


def test_reactive_stepping_switch_from_a_dict():
    on = rstep.WalkingEngine(parameters={"step_modifier": {"enabled": True}})
    off = rstep.WalkingEngine(parameters={"step_modifier": {"enabled": False}})
    assert on.parameters()["step_modifier"]["enabled"]
    assert not off.parameters()["step_modifier"]["enabled"]


def test_preview_controller_tracks_a_constant_reference():
    c = rstep.PreviewController()
    n = c.gains["parameters"]["preview"]
    c.reset()
    for _ in range(n):
        c.push_reference(0.05, 0.0)
    assert c.preview_ready
    for _ in range(600):
        frame = c.step()  # open loop: the observer is the model
        c.push_reference(0.05, 0.0)
    assert frame["x"]["next"][2] == pytest.approx(0.05, abs=1e-6)  # zero steady-state error
    assert frame["y"]["next"][2] == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(ValueError, match="give both"):
        c.step(com=(0.0, 0.0))
