"""timing(): `rstep experiment timing` through Python, its statistics against its own frame
times, and the paper's ordering (the preview engine's frame far below the 100 Hz MPC's)."""

import numpy as np
import pytest

import rstep

KEYS = {"mean_us", "median_us", "p99_us", "max_us", "stance_change_max_us", "samples"}


def test_timing_reports_every_configuration_from_its_frame_times():
    result = rstep.timing(duration=0.5, cold=False, resolve=False)
    series = result.pop("series")
    assert result.pop("machine")
    assert set(result) == {"preview_engine", "mpc_10hz_fixed", "mpc_10hz_varying",
                           "mpc_100hz_fixed", "mpc_100hz_varying", "mpc_100hz_structured"}
    assert set(series) == set(result)
    for name, stats in result.items():
        assert set(stats) == KEYS, name
        times = series[name]["compute_us"]
        assert stats["samples"] == len(times) == len(series[name]["time_s"]) > 0, name
        assert stats["mean_us"] == pytest.approx(np.mean(times), rel=1e-9), name
        assert stats["median_us"] == pytest.approx(np.median(times), rel=1e-9), name
        assert stats["max_us"] == pytest.approx(np.max(times), rel=1e-12), name
        assert not series[name]["fell"] and series[name]["failed_solves"] == 0, name
    assert result["mpc_100hz_fixed"]["samples"] == 10 * result["mpc_10hz_fixed"]["samples"]
    # Orders of magnitude apart, whatever the machine's load.
    assert result["preview_engine"]["median_us"] < 0.01 * result["mpc_100hz_fixed"]["median_us"]
    assert result["mpc_100hz_structured"]["median_us"] < result["mpc_100hz_fixed"]["median_us"]
    assert series["mpc_100hz_fixed"]["variables"] > series["mpc_10hz_fixed"]["variables"] > 0


def test_timing_options_are_checked():
    with pytest.raises(ValueError, match=r"^--duration = 0: "):
        rstep.timing(duration=0)
