"""The biped in MuJoCo: its MJCF, the model loaded from it, and the closed loop on its floor.

Writing the MJCF needs nothing beyond biped9; loading it needs the ``mujoco`` extra
(``pip install biped9[mujoco]``), imported on first use.

Example:
    >>> from biped9.mujoco import MujocoBiped, write_mjcf
    >>> from biped9.model import nominal_parameters
    >>> write_mjcf(nominal_parameters(), "out")  # doctest: +SKIP
    PosixPath('out/biped9.xml')
    >>> biped = MujocoBiped()  # the nominal robot on a planar floating root
    >>> result = walk_mujoco(WalkConfig(steps=1))  # doctest: +SKIP
"""

from biped9.mujoco.mjcf import (
    CONTACT_POINTS,
    INTEGRATORS,
    MJCF_FILENAME,
    ROOT_JOINTS,
    STANCES,
    MujocoSettings,
    mjcf_xml,
    write_mjcf,
)
from biped9.mujoco.model import AIR_JOINTS, MujocoBiped
from biped9.mujoco.plant_loop import mujoco_settings, walk_mujoco

__all__ = [
    "AIR_JOINTS",
    "CONTACT_POINTS",
    "INTEGRATORS",
    "MJCF_FILENAME",
    "ROOT_JOINTS",
    "STANCES",
    "MujocoBiped",
    "MujocoSettings",
    "mjcf_xml",
    "mujoco_settings",
    "walk_mujoco",
    "write_mjcf",
]
