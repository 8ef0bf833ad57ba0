"""The biped's MJCF loaded in MuJoCo, in the coordinates of Pinocchio's left-rooted air model.

The MJCF (`biped9.mujoco.mjcf`) gives the root the air model's joints in the air model's order
and with its axes (``root_x`` along +x, ``root_z`` along +z, then hinges about +y), so MuJoCo's
qpos and qvel are the air model's q and v (the paper's D_a coordinates, x_T and y_T first), each
entry found by joint name rather than assumed. `MujocoBiped` evaluates the terms of eq. (2)
there, D(q) by ``mj_fullM`` and C(q, q') q' + G(q) as MuJoCo's ``qfrc_bias``, to compare them
with Pinocchio's.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from biped9.errors import UnknownNameError, check_shape
from biped9.model.parameters import RobotParameters, nominal_parameters
from biped9.model.urdf import joint_names
from biped9.mujoco._deps import import_mujoco
from biped9.mujoco.mjcf import ROOT_JOINTS, MujocoSettings, mjcf_xml

#: The air model's coordinates by joint name: x, z, pitch of the left toe's M, then the joints.
AIR_JOINTS = ROOT_JOINTS + joint_names("left")
_NV = len(AIR_JOINTS)


class MujocoBiped:
    """A robot's MJCF in MuJoCo, with its state read and written as the air model's (q, v).

    Args:
        params: the robot (default: the paper's Table I).
        settings: simulation and contact parameters (default: `MujocoSettings()`).

    Attributes:
        params: the robot.
        settings: the settings written into the MJCF.
        xml: the MJCF text loaded.
        model: the ``mujoco.MjModel``.
        data: its ``mujoco.MjData`` (scratch space of the methods below; not thread-safe).

    Raises:
        MissingDependencyError: if mujoco is not installed.

    Example:
        >>> biped = MujocoBiped()
        >>> biped.mass_matrix(np.zeros(11)).shape
        (11, 11)
    """

    def __init__(
        self, params: RobotParameters | None = None, settings: MujocoSettings | None = None
    ) -> None:
        self._mujoco = import_mujoco()
        self.params = params if params is not None else nominal_parameters()
        self.settings = settings if settings is not None else MujocoSettings()
        self.xml = mjcf_xml(self.params, self.settings)
        self.model: Any = self._mujoco.MjModel.from_xml_string(self.xml)
        self.data: Any = self._mujoco.MjData(self.model)
        ids = [self.model.joint(name).id for name in AIR_JOINTS]
        #: qpos[qpos_index] is the air model's q, qvel[dof_index] its v
        self.qpos_index = np.array([self.model.jnt_qposadr[i] for i in ids])
        self.dof_index = np.array([self.model.jnt_dofadr[i] for i in ids])

    # --- state --------------------------------------------------------------------------------
    def set_state(self, q_air: np.ndarray, v_air: np.ndarray | None = None) -> None:
        """Write the air model's (q, v) into ``data.qpos``/``data.qvel`` (v: zero if omitted).

        Args:
            q_air: (11,) x, z [m] and pitch [rad] of the left toe's M, then the 8 joints [rad].
            v_air: (11,) their rates [m/s, rad/s].

        Raises:
            ShapeError: for an input of the wrong shape.
        """
        check_shape("q_air", np.asarray(q_air), (_NV,))
        v_air = np.zeros(_NV) if v_air is None else v_air
        check_shape("v_air", np.asarray(v_air), (_NV,))
        self.data.qpos[self.qpos_index] = q_air
        self.data.qvel[self.dof_index] = v_air

    def air_state(self) -> tuple[np.ndarray, np.ndarray]:
        """The air model's (q, v) of ``data``: two (11,) arrays (copies)."""
        return self.data.qpos[self.qpos_index].copy(), self.data.qvel[self.dof_index].copy()

    # --- the terms of eq. (2) -----------------------------------------------------------------
    def mass_matrix(self, q_air: np.ndarray) -> np.ndarray:
        """D(q): (11, 11) joint-space inertia matrix, MuJoCo's ``mj_fullM``, in air-model order."""
        self.set_state(q_air)
        self._mujoco.mj_forward(self.model, self.data)
        M = np.zeros((self.model.nv, self.model.nv))
        self._mujoco.mj_fullM(self.model, self.data, M)
        return M[np.ix_(self.dof_index, self.dof_index)]

    def bias(self, q_air: np.ndarray, v_air: np.ndarray) -> np.ndarray:
        """C(q, q') q' + G(q): (11,), MuJoCo's ``qfrc_bias`` [N, N m], in air-model order."""
        self.set_state(q_air, v_air)
        self._mujoco.mj_forward(self.model, self.data)
        return self.data.qfrc_bias[self.dof_index].copy()

    # --- kinematics ---------------------------------------------------------------------------
    def _site_id(self, name: str) -> int:
        site_id = self._mujoco.mj_name2id(self.model, self._mujoco.mjtObj.mjOBJ_SITE, name)
        if site_id < 0:
            names = [self.model.site(i).name for i in range(self.model.nsite)]
            raise UnknownNameError("site", name, names)
        return int(site_id)

    def site_position(self, q_air: np.ndarray, name: str) -> np.ndarray:
        """(x, z) of site ``name`` (a URDF point frame: "left_A", "trunk_top", ...) [m]."""
        site_id = self._site_id(name)
        self.set_state(q_air)
        self._mujoco.mj_kinematics(self.model, self.data)
        return self.data.site_xpos[site_id][[0, 2]].copy()

    def site_velocity(self, q_air: np.ndarray, v_air: np.ndarray, name: str) -> np.ndarray:
        """(x', z', pitch') of site ``name``: its velocity in the world and its pitch rate."""
        site_id = self._site_id(name)
        self.set_state(q_air, v_air)
        self._mujoco.mj_forward(self.model, self.data)
        twist = np.zeros(6)  # (angular, linear), world-aligned axes at the site
        self._mujoco.mj_objectVelocity(
            self.model, self.data, self._mujoco.mjtObj.mjOBJ_SITE, site_id, twist, 0
        )
        return np.array([twist[3], twist[5], twist[1]])
