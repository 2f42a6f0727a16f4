"""rstep: the walking engine with reactive stepping (ZMP preview control with observer), its
plants (the 3D-LIPM robot, the Nao in MuJoCo) and experiments, bound from the C++ libraries.
docs/python.md lists the API."""

import pathlib as _pathlib

from ._rstep import *  # noqa: F401,F403
from ._rstep import _set_data_dir

# Installed (cmake --install, the .deb): <prefix>/lib/python3/dist-packages/rstep, with the
# robot descriptions and engine parameters in <prefix>/share/rstep. Otherwise the module uses
# the source tree it was built from.
_installed = _pathlib.Path(__file__).resolve().parents[4] / "share" / "rstep"
if (_installed / "robots" / "nao_v5.yaml").is_file():
    _set_data_dir(str(_installed))
