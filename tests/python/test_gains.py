"""gains() against `rstep gains`, and parameter errors as ValueError naming the parameter."""

import json

import numpy as np
import pytest

import rstep


def cli_gains(rstep_cli, *flags):
    return json.loads(rstep_cli("gains", *flags))


@pytest.mark.parametrize("keywords, flags", [
    ({}, []),
    ({"zc": 0.3, "preview": 50, "qe": 1.0, "r": 1e-6}, ["--zc", 0.3, "--preview", 50, "--qe", 1,
                                                      "--r", 1e-6]),
])
def test_gains_equal_the_cli(rstep_cli, keywords, flags):
    cli = cli_gains(rstep_cli, *flags)
    g = rstep.gains(**keywords)
    assert g["Gd"].shape == (g["parameters"]["preview"],)
    assert g["Ge"].shape == (g["parameters"]["preview"], 3)
    assert g["L"].shape == (3, 2)
    for key in ("Gi", "Gx", "Gd", "L", "Ge", "residual", "spectral_radius", "observer_residual",
                "observer_spectral_radius"):
        np.testing.assert_allclose(g[key], np.asarray(cli[key]), rtol=0, atol=1e-12, err_msg=key)
    for key in ("g", "zc", "dt", "preview", "qe", "qx", "r"):
        assert g["parameters"][key] == cli["parameters"][key]


def test_gains_are_a_stabilising_solution():
    g = rstep.gains(zc=0.3)
    assert g["spectral_radius"] < 1 and g["observer_spectral_radius"] < 1
    assert g["residual"] < 1e-9
    assert g["P"].shape == (4, 4)
    np.testing.assert_allclose(g["P"], g["P"].T, rtol=1e-9, atol=0)


def test_a_bad_parameter_names_itself():
    with pytest.raises(ValueError, match=r"^preview\.zc = 0: must be finite and > 0 \(m\)"):
        rstep.gains(zc=0)
    with pytest.raises(ValueError, match=r"^preview\.preview = 1: "):
        rstep.gains(preview=1)
    with pytest.raises(ValueError, match=r"^preview\.zc = 'high': must be a number"):
        rstep.gains(zc="high")
    with pytest.raises(ValueError, match=r"^preview\.height = \(unknown key\): unknown key; "
                                         r"allowed here: g, zc, dt"):
        rstep.gains(height=0.3)


def test_parameters_dicts_round_trip(source_dir):
    defaults = rstep.default_parameters()
    assert defaults["preview"]["discretization"] == "exact"
    assert rstep.load_parameters(defaults) == defaults
    shipped = rstep.load_parameters(source_dir / "data" / "engine" / "mujoco.yaml")
    assert shipped != defaults
    assert rstep.load_parameters(rstep.data_file("engine/mujoco.yaml")) == shipped
    with pytest.raises(ValueError, match=r"^walking\.step_duration = -1: "):
        rstep.load_parameters({"walking": {"step_duration": -1.0}})
    with pytest.raises(ValueError, match=r"^step_modifier\.enabled = 1: must be True or False"):
        rstep.load_parameters({"step_modifier": {"enabled": 1}})
