"""The Nao in MuJoCo through Python: NaoSimulation stepped by hand is walk(plant='mujoco'), and
experiment() is `rstep experiment push`."""

import numpy as np
import pytest

import rstep

pytestmark = pytest.mark.skipif(not rstep.HAVE_MUJOCO, reason="built without rstep_mujoco")


def test_a_loop_in_python_is_the_library_walk():
    engine = rstep.WalkingEngine(parameters=rstep.data_file("engine/mujoco_stiff.yaml"))  # stiff's set
    sim = rstep.NaoSimulation()
    sim.reset(engine.standing_pose())
    angles, truth = [], []
    for k in range(150):
        request = rstep.WalkRequest(0.1, 0.0, 0.0, walk=k * 0.01 >= 0.5)
        truth.append(sim.joint_angles)  # the log's truth: the state the frame starts from
        angles.append(engine.step(request, sim.sensors()))
        sim.step(angles[-1])
    assert not sim.fallen and sim.time == pytest.approx(1.5)
    log = rstep.walk(plant="mujoco", duration=1.5)["log"]
    for j, name in enumerate(rstep.JOINT_NAMES):
        np.testing.assert_array_equal(np.array(angles)[:, j], log["q_" + name], err_msg=name)
        np.testing.assert_array_equal(np.array(truth)[:, j], log["q_true_" + name], err_msg=name)


def test_a_push_experiment_is_rstep_experiment_push(cli_json, tmp_path):
    options = {"trials": 1, "duration": 2.5, "time": 1.5, "window": 0.2, "jobs": 2}
    flags = [f"--{key}={value}" for key, value in options.items()]
    cli = cli_json(tmp_path, "results.json", "experiment", "push", *flags)
    result = rstep.experiment("push", **options)
    trials = result.pop("trials")
    assert result == cli
    assert [t["configuration"] for t in trials] == ["reactive", "no_reactive"]
    assert [t["fell"] for t in trials] == [c["falls"] == 1 for c in cli["configurations"]]
    assert all(1.5 <= t["disturbance_time"] < 1.7 for t in trials)


def test_experiment_errors_name_the_option():
    with pytest.raises(ValueError, match=r"^experiment = 'jump'"):
        rstep.experiment("jump")
    with pytest.raises(ValueError, match=r"^--push-force = -1: "):
        rstep.experiment("push", push_force=-1.0)
    with pytest.raises(ValueError, match=r"^mujoco\.profile = "):
        rstep.NaoSimulation(profile="wobbly")
