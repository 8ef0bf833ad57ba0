"""biped9's compiled kernels (`biped9/native.py`); everything else is in pyproject.toml.

Each kernel's results are bitwise those of its Python twin only without fused multiply-adds and
fast math. All are optional: a machine without a C or C++ compiler gets the twins (and a
warning). The plant substep (C++) is compiled against Pinocchio's headers and linked to its
library: those of the environment biped9 is installed into when pin is there already, else
those of pip's build environment (pyproject.toml's build requirements, the version biped9
pins); Eigen's headers come from cmeel-eigen (biped9/hybrid/substep.py says why its bits are
its twins').
"""

from __future__ import annotations

import sys
from pathlib import Path

from setuptools import Extension, setup

BITWISE = ["-O2", "-ffp-contract=off", "-fno-fast-math"]


#: The headers the kernels include: a change to one rebuilds them all.
HEADERS = ["biped9/_buffers.h", "biped9/hybrid/_rk4.h"]


def c_kernel(name: str, source: str, *flags: str) -> Extension:
    """A C kernel of biped9, beside `HEADERS`."""
    return Extension(
        name,
        [source],
        depends=HEADERS,
        extra_compile_args=[*BITWISE, *flags],
        optional=True,
    )


def cmeel_prefix(headers: str) -> Path | None:
    """The first cmeel prefix on the path with ``include/<headers>``, or None.

    pin and cmeel-eigen install into a ``cmeel.prefix`` inside their site-packages, whose own
    site-packages their cmeel.pth puts on the path. In an isolated build, pip takes the target
    environment's site-packages off the path but not what its cmeel.pth added (read when the
    interpreter started), and that comes first: the target's Pinocchio, when pin is installed
    there, is found before the build environment's (whose prefix is found inside its
    site-packages). ``pip install --no-build-isolation`` needs cmeel-eigen in the target.
    """
    for entry in map(Path, sys.path):
        for prefix in (entry / "cmeel.prefix", *entry.parents[2:3]):
            if prefix.name == "cmeel.prefix" and (prefix / "include" / headers).is_dir():
                return prefix
    return None


def substep_kernel() -> list[Extension]:
    """The plant substep, or nothing (with a note) when the build has no Pinocchio headers."""
    pinocchio, eigen = cmeel_prefix("pinocchio"), cmeel_prefix("eigen3")
    if pinocchio is None or eigen is None:
        print(
            "biped9: no Pinocchio and Eigen headers (pin, cmeel-eigen) to build the plant "
            "substep against: it will run its Python twin",
            file=sys.stderr,
        )
        return []
    print(f"biped9: the plant substep against {pinocchio} (Eigen: {eigen})", file=sys.stderr)
    return [
        Extension(
            "biped9.hybrid._substep",
            ["biped9/hybrid/_substep.cpp"],
            depends=HEADERS,
            include_dirs=[str(pinocchio / "include"), str(eigen / "include" / "eigen3")],
            library_dirs=[str(pinocchio / "lib")],
            libraries=[
                "pinocchio_default",
                f"boost_python{sys.version_info[0]}{sys.version_info[1]}",
            ],
            # Pinocchio's own compile definitions (its CMake config): the same Model and Data
            # layout, and the algorithms the library instantiates called there
            define_macros=[
                ("PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", None),
                ("BOOST_MPL_LIMIT_LIST_SIZE", "30"),
                ("BOOST_MPL_LIMIT_VECTOR_SIZE", "30"),
                ("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None),
                ("BOOST_FUSION_INVOKE_MAX_ARITY", "12"),
            ],
            extra_compile_args=[*BITWISE, "-std=c++17", "-Wno-deprecated-declarations"],
            # an installed biped9 finds the library beside it (site-packages/cmeel.prefix/lib);
            # a checkout built in place finds it loaded by `import pinocchio` (substep.py)
            extra_link_args=["-Wl,-rpath,$ORIGIN/../../cmeel.prefix/lib"],
            language="c++",
            optional=True,
        )
    ]


setup(
    ext_modules=[
        c_kernel(
            "biped9.control._smc_kernel",
            "biped9/control/_smc_kernel.c",
            "-fno-builtin-sin",
            "-fno-builtin-cos",
        ),
        c_kernel("biped9.control._filter_kernel", "biped9/control/_filter_kernel.c"),
        c_kernel("biped9.hybrid._rk4_kernel", "biped9/hybrid/_rk4_kernel.c"),
        c_kernel("biped9.sim._watch_kernel", "biped9/sim/_watch_kernel.c"),
        *substep_kernel(),
    ]
)
