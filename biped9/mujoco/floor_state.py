"""What the walk on the MuJoCo floor reads and sets (coordinates, loads, the support toe's weld).

The controller's measurements come from here, as on the ideal plant they come from the plant
state: the joints in the support-rooted chain, the trunk's pitch (its inertial sensor), the
sole's loads per contact point, and which points touch the floor.
"""

from __future__ import annotations

import numpy as np

from biped9.hybrid.energy import mechanical_energy
from biped9.model.coordinates import swap_support
from biped9.model.robot import Robot
from biped9.mujoco.floor import Floor
from biped9.mujoco.model import MujocoBiped


class FloorState:
    """The MuJoCo biped on its floor, as the walk sees it.

    Args:
        biped: the true robot's MuJoCo model and data.
        floor: its floor contacts.
        true: the true robot (its left-rooted air model gives the world coordinates).

    Attributes:
        held: the toe the weld holds ("held" stance), or None.
    """

    def __init__(self, biped: MujocoBiped, floor: Floor, true: Robot) -> None:
        self.biped, self.floor, self.true = biped, floor, true
        self.world_air = true.model("left", "air")
        self.held: str | None = None

    def world(self) -> tuple[np.ndarray, np.ndarray]:
        """The left-rooted air model's (q, v): MuJoCo's qpos and qvel."""
        return self.biped.air_state()

    def energy(self) -> float:
        """The robot's kinetic plus potential energy [J] (`mechanical_energy`)."""
        return mechanical_energy(self.world_air, *self.world())

    def trunk(self) -> tuple[float, float]:
        """The trunk's pitch [rad] and pitch rate [rad/s] over the ground (its inertial sensor)."""
        q, v = self.world()
        return (
            self.world_air.frame_pitch(q, "trunk"),
            float(self.world_air.frame_velocity(q, v, "trunk")[2]),
        )

    def joints(self, support: str) -> tuple[np.ndarray, np.ndarray]:
        """(j, j') (8,) each in the chain rooted at ``support``."""
        q, v = self.world()
        if support != "left":
            q, v = swap_support(self.true, "left", q, v)
        return q[3:], v[3:]

    def toe_pitch(self, support: str) -> float:
        """Pitch of the support's toe segment off the ground [rad]."""
        return float(self.world_air.frame_pitch(self.world()[0], f"{support}_toe"))

    def release(self) -> None:
        """Release both toes' welds ("held" stance): the feet rest on their contacts only."""
        model, data = self.biped.model, self.biped.data
        for side in ("left", "right"):
            data.eq_active[model.equality(f"{side}_stance").id] = False
            self.floor.enable((f"{side}_M", f"{side}_B"), True)
        self.held = None
        self.forward()

    def held_loads(self, side: str) -> np.ndarray:
        """(f_M, f_B) [N]: the welded toe's wrench as the normal loads of its M and B."""
        _, F_z, M_y = self.floor.toe_wrench(side)
        x_B = float(self.floor.point_xz(f"{side}_B")[0] - self.floor.point_xz(f"{side}_M")[0])
        f_B = -M_y / x_B  # M_y = -x_B f_B about M (`floor.support_reaction`)
        return np.array([F_z - f_B, f_B])

    def forces(self) -> dict[str, np.ndarray]:
        """The floor's forces per point (`Floor.forces`), the welded toe's from its weld."""
        forces = self.floor.forces()
        if self.held is not None:
            F_x = self.floor.toe_wrench(self.held)[0]
            f_M, f_B = self.held_loads(self.held)
            forces[f"{self.held}_M"] = np.array([F_x, f_M])
            forces[f"{self.held}_B"] = np.array([0.0, f_B])
        return forces

    def touching(self) -> set[str]:
        """The points on the ground (`Floor.touching`), the welded toe's M and B among them."""
        on = self.floor.touching()
        return on | {f"{self.held}_M", f"{self.held}_B"} if self.held is not None else on

    def hold(self, support: str) -> None:
        """Weld the ``support`` toe where it is and release the other ("held" stance)."""
        model, data = self.biped.model, self.biped.data
        for side in ("left", "right"):
            data.eq_active[model.equality(f"{side}_stance").id] = side == support
        self.floor.enable((f"{support}_M", f"{support}_B"), False)  # the weld carries them
        self.held = support
        anchor = model.body(f"{support}_anchor").mocapid[0]
        toe = model.body(f"{support}_toe").id
        # held flat on the floor where it landed, as the ideal plant's exchange sets the landed
        # root's residual height and pitch to zero (`PlantState.snap`)
        data.mocap_pos[anchor] = (data.xpos[toe][0], 0.0, 0.0)
        data.mocap_quat[anchor] = (1.0, 0.0, 0.0, 0.0)
        self.forward()

    def forward(self) -> None:
        """MuJoCo's forward dynamics at the current state (contacts and forces up to date)."""
        self.biped._mujoco.mj_forward(self.biped.model, self.biped.data)
