"""The multipliers of several ``biped9 stability --json`` reports in one unit-circle figure.

Usage::

    biped9 stability --json > nominal_smc.json
    biped9 stability --controller computed-torque --json > nominal_ct.json
    python scripts/plot_stability.py --out docs/figures/stability_multipliers.png \
        "nominal, smc=nominal_smc.json" "nominal, computed torque=nominal_ct.json"
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

from biped9.plots.stability import multipliers_of, plot_multipliers


def main(argv: list[str] | None = None) -> int:
    """Read the LABEL=FILE reports and write the figure; 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reports", nargs="+", metavar="LABEL=FILE")
    parser.add_argument("--out", type=Path, required=True, help="the figure (.png)")
    args = parser.parse_args(argv)
    matplotlib.use("Agg")
    named = {}
    for item in args.reports:
        label, _, path = item.rpartition("=")
        named[label] = multipliers_of(json.loads(Path(path).read_text()))
    ax = plot_multipliers(named)
    ax.figure.savefig(args.out, dpi=120, bbox_inches="tight")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
