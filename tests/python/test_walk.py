"""walk() against `rstep walk`, and what the walks show: no fall undisturbed, a push that
reactive stepping survives and the engine without it does not."""

import numpy as np
import pytest

import rstep

# 40 N forward for 0.1 s at 3 s (4 N s): found by running it, the walk without reactive
# stepping falls, the one with it takes modified steps and walks on.
PUSH = (3.0, 40.0, 0.0, 0.1)


@pytest.mark.parametrize("keywords, flags", [
    ({"duration": 6.0, "pushes": [PUSH]}, ["--duration", 6, "--push", "3:40,0:0.1"]),
    ({"duration": 5.0, "speed": (0.05, 0.02, 0.1), "stop": 4.0, "reactive": False,
      "com_noise": 0.001, "seed": 3, "delay": 2},
     ["--duration", 5, "--speed", "0.05,0.02,0.1", "--stop", 4, "--no-reactive",
      "--com-noise", 0.001, "--seed", 3, "--delay", 2]),
])
def test_the_summary_and_log_are_rstep_walks(cli_json, tmp_path, keywords, flags):
    cli = cli_json(tmp_path, "summary.json", "walk", *flags)
    run = rstep.walk(**keywords)
    assert run["summary"] == cli
    header = (tmp_path / "log.csv").read_text().splitlines()[0].split(",")
    assert list(run["log"]) == header
    table = np.loadtxt(tmp_path / "log.csv", delimiter=",", skiprows=1)
    for i, name in enumerate(header):
        np.testing.assert_allclose(run["log"][name], table[:, i], rtol=1e-15, atol=0, err_msg=name)


def test_an_undisturbed_walk_does_not_fall():
    run = rstep.walk(duration=10.0)
    s = run["summary"]
    assert not s["fell"] and s["fall_time"] is None
    assert s["steps"] > 10
    assert s["average_speed"]["vx"] == pytest.approx(0.1, abs=0.02)
    assert run["log"]["time"].shape == (1000,)
    assert len(run["footsteps"]) == s["steps"]


def test_reactive_stepping_saves_the_pushed_robot():
    reactive = rstep.walk(duration=7.0, pushes=[PUSH])["summary"]
    fixed = rstep.walk(duration=7.0, pushes=[PUSH], reactive=False)["summary"]
    assert not reactive["fell"] and reactive["modified_steps"] > 0
    assert fixed["fell"] and fixed["fall_time"] > PUSH[0]
    assert fixed["modified_steps"] == 0


def test_bad_options_name_themselves():
    with pytest.raises(ValueError, match=r"^--duration = -1: "):
        rstep.walk(duration=-1.0)
    with pytest.raises(ValueError, match=r"pushes\[0\]"):
        rstep.walk(pushes=[(1.0, 2.0)])
    with pytest.raises(ValueError, match=r"^plant = 'moon': must be lipm"):
        rstep.walk(plant="moon")
    with pytest.raises(ValueError, match=r"^walking\.step_duration = 0: "):
        rstep.walk(parameters={"walking": {"step_duration": 0.0}})


def test_a_long_walk_releases_the_gil():
    import threading

    done = {}
    worker = threading.Thread(target=lambda: done.update(rstep.walk(duration=300.0, log=False)))
    worker.start()
    spins = 0
    while worker.is_alive():  # runs only while the walk does not hold the GIL
        spins += 1
    worker.join()
    assert not done["summary"]["fell"]
    assert spins > 10000
