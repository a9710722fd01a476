"""How many magnets? Runs the `magnet_count` study in-process and plots the coupling's
stiffness against the number of magnets N, one curve per reconfiguration angle alpha.

    python examples/python/magnet_count.py [OUT.png]      (from the repository root)

Needs the rmct wheel (README, "Python") and matplotlib.
"""

from __future__ import annotations

import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt

import rmct


def main(out: str = "out/magnet_count_stiffness.png") -> None:
    df = rmct.run_study("magnet_count")  # the rows of results.csv, as a DataFrame
    ok = df[df.error.isna()]
    fig, ax = plt.subplots(figsize=(6, 4))
    for alpha, rows in ok.groupby("operating.alpha_deg"):
        rows = rows.sort_values("magnetics.pole_count")
        ax.plot(rows["magnetics.pole_count"], rows["stiffness_nm_per_rad"], "o-",
                label=f"α = {alpha:g}°")
    ax.set_xlabel("number of magnets N")
    ax.set_ylabel("stiffness at twist 0 [N·m/rad]")
    ax.set_title("magnet_count: same magnet mass, reluctance network")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    import os

    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"{out}: stiffness vs N for alpha = {sorted(ok['operating.alpha_deg'].unique())} deg")


if __name__ == "__main__":
    main(*sys.argv[1:])
