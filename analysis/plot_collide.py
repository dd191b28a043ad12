"""Fig. 11 of the paper: tangential restitution beta against cot(gamma), DEM and Walton."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main(out):
    out = Path(out)
    d = np.genfromtxt(out / "beta_vs_gamma.csv", delimiter=",", names=True)
    s = json.loads((out / "summary.json").read_text())
    fig, ax = plt.subplots(figsize=(5, 3.8))
    order = np.argsort(d["cot_gamma"])
    ax.plot(d["cot_gamma"][order], d["beta_walton"][order], "-", color="k", label="Walton (model $\\beta_0$, $\\gamma_c$)")
    ax.plot(d["cot_gamma"], d["beta_measured"], "o", mfc="none", label=f"DEM, speed {s['impact_speed']:g}")
    ax.plot(d["cot_gamma"], d["beta_measured_slow"], "x", ms=4, label="DEM, speed/100")
    ax.axvline(s["cot_gamma_c"], ls=":", color="gray")
    ax.set_xlim(0, 4)
    ax.set_ylim(-1.05, 1.0)
    ax.set_xlabel(r"$\cot\gamma$")
    ax.set_ylabel(r"$\beta$")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(out / "beta_vs_gamma.png", dpi=130)


if __name__ == "__main__":
    main(sys.argv[1])
