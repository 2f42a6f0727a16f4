"""envelope() against `rstep experiment envelope`, and the shape of its result."""

import pytest

import rstep

SMALL = {"directions": 2, "phases": 2, "impulse_max": 4.0, "resolution": 0.5, "settle": 2.0}


def test_a_small_envelope_is_rstep_experiment_envelopes(cli_json, tmp_path):
    flags = [f"--{key.replace('_', '-')}={value}" for key, value in SMALL.items()]
    cli = cli_json(tmp_path, "envelope.json", "experiment", "envelope", *flags, "--jobs", 2)
    result = rstep.envelope(**SMALL, jobs=2)
    cells = result.pop("cells")
    assert result == cli
    names = [c["name"] for c in result["configurations"]]
    assert names == ["reactive", "no_reactive"]
    assert len(cells) == len(names) * SMALL["directions"] * SMALL["phases"]
    for c in cells:
        assert 0 <= c["threshold"] <= SMALL["impulse_max"]
        assert c["walks"] >= 1 and c["support"] in ("left", "right")
    for configuration in result["configurations"]:
        assert not configuration["baseline_fell"]
        for direction, cell_group in zip(configuration["directions"], range(SMALL["directions"])):
            thresholds = [c["threshold"] for c in cells
                          if c["configuration"] == configuration["name"] and
                          c["direction"] == cell_group]
            assert direction["thresholds_ns"] == thresholds


def test_envelope_options_are_checked():
    with pytest.raises(ValueError, match=r"^--directions = 0: "):
        rstep.envelope(directions=0)
    with pytest.raises(ValueError, match=r"configurations"):
        rstep.envelope(configurations=["reactive", "sideways"])


def test_every_cell_is_walked_with_each_noise_realisation():
    small = dict(SMALL, directions=1, phases=2)
    result = rstep.envelope(**small, seeds=2, jobs=2, configurations=["reactive"])
    cells = result["cells"]
    assert result["seeds"] == 2
    assert len(cells) == 2 * 2
    for phase in range(2):
        pair = [c for c in cells if c["phase"] == phase]
        assert [c["realisation"] for c in pair] == [0, 1]
        assert pair[0]["seed"] != pair[1]["seed"]
        # Without noise every realisation walks alike; the cell's threshold is their median.
        assert pair[0]["threshold"] == pair[1]["threshold"]
        assert result["configurations"][0]["directions"][0]["thresholds_ns"][phase] == \
            pair[0]["threshold"]
