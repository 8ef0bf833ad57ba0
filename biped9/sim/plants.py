"""The plants a walk runs on, behind one call: biped9's exact hybrid model or MuJoCo's floor.

``"ideal"`` is `biped9.sim.simulator.walk`, the paper's model made exact (`biped9.hybrid`);
``"mujoco"`` is `biped9.mujoco.plant_loop.walk_mujoco` on the floor of `mujoco_settings`, with
the support toe held (``stance="held"``, the paper's fixed base) or free. Both take the same
`WalkConfig` and give the same `WalkResult`, so a command or a sweep names the plant and
nothing else changes. MuJoCo is imported only when its plant is asked for (an optional extra).
"""

from __future__ import annotations

from collections.abc import Callable

from biped9.errors import ParameterError, UnknownNameError
from biped9.gait.walking_reference import WalkingReference
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import WalkResult, walk

#: The plants, the ideal one first (the default).
PLANTS = ("ideal", "mujoco")


def check_plant(plant: object, stance: str = "held") -> str:
    """``plant`` if it is one of `PLANTS` and ``stance`` applies to it.

    Raises:
        UnknownNameError: listing the plants.
        ParameterError: for a stance other than "held" on the ideal plant, whose support
            foot is held by its model (the stance is the MuJoCo floor's option).
    """
    if plant not in PLANTS:
        raise UnknownNameError("plant", str(plant), PLANTS)
    if plant == "ideal" and stance != "held":
        raise ParameterError(
            f"the stance {stance!r} is the MuJoCo floor's (--plant mujoco); the ideal "
            "plant holds its support foot by its model"
        )
    return str(plant)


def require_plant(plant: str, stance: str = "held") -> None:
    """Check that ``plant`` (with ``stance``) can run here, before any work starts.

    Raises:
        UnknownNameError, ParameterError: as `check_plant`.
        MissingDependencyError: for "mujoco" without the mujoco extra (what to install).
    """
    if check_plant(plant, stance) == "mujoco":
        from biped9.mujoco._deps import import_mujoco

        import_mujoco()


def walk_on(
    plant: str,
    config: WalkConfig,
    progress: Callable[[float], None] | None = None,
    *,
    stance: str = "held",
    reference: WalkingReference | None = None,
) -> WalkResult:
    """Walk ``config`` on ``plant`` (module doc); ``stance`` is the MuJoCo floor's.

    Raises:
        UnknownNameError, ParameterError: as `check_plant`.
        MissingDependencyError: for "mujoco" without the mujoco extra.
    """
    if check_plant(plant, stance) == "ideal":
        return walk(config, progress, reference=reference)
    from biped9.mujoco.plant_loop import mujoco_settings, walk_mujoco

    return walk_mujoco(config, mujoco_settings(config, stance), progress, reference=reference)
