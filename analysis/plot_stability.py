#!/usr/bin/env python3
"""Figures of `granshear stability OUT` (docs/stability.md): growth rates against k, L_c against
e for several nu, the stability map in (nu, e) for the paper's size, the Couette spectrum.
Usage: plot_stability.py OUT  (writes OUT/figures/*.png)."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(out, name):
    path = os.path.join(out, name)
    if not os.path.exists(path):
        return None
    return np.genfromtxt(path, delimiter=",", names=True)


def couette_spectrum_panel(ax, spec, xlabel, ylabel, title, title_size=None):
    """The plane Couette eigenvalues of couette_spectrum.csv in the complex plane, one colour per
    k_x (also Fig. 13 of `granshear reproduce`'s report)."""
    for kx in np.unique(spec["kx"]):
        m = spec["kx"] == kx
        lab = "k_x = 0" if kx == 0 else "L_x = %.0f" % (2 * np.pi / kx)
        ax.plot(spec["im"][m], spec["re"][m], "o", ms=3, label=lab)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=title_size)
    ax.legend(fontsize=7)


def growth_rates(out, s, fig_dir):
    hcs = load(out, "hcs_modes.csv")
    usf = load(out, "usf_layering_modes.csv")
    spec = load(out, "couette_spectrum.csv")
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.3))
    if hcs is not None:
        ax[0].semilogx(hcs["k"], hcs["shear"], label="shear (vortex) mode")
        ax[0].semilogx(hcs["k"], hcs["long1_re"], label="heat (clustering) mode: largest longitudinal")
        h = s.get("hcs", {})
        for key, ls in (("k_shear", ":"), ("k_heat", "--")):
            if h.get(key):
                ax[0].axvline(h[key], color="grey", ls=ls, lw=0.8)
        ax[0].axhline(0, color="k", lw=0.6)
        ax[0].axvline(2 * np.pi / s["channel_width"], color="r", lw=0.6, label="k = 2 pi / Delta")
        ax[0].set_ylim(-0.1, 1.3 * max(1e-9, np.nanmax(hcs["shear"])))
        ax[0].set_xlabel("k sigma")
        ax[0].set_ylabel("growth rate per unit tau")
        ax[0].set_title(f"HCS nu = {s['nu']:g}, e = {s['e']:g}")
        ax[0].legend(fontsize=7)
    if usf is not None:
        ax[1].semilogx(usf["k"], usf["s1_re"], label="largest Re s (k_x = 0)")
        ax[1].semilogx(usf["k"], usf["s2_re"], lw=0.8, label="second")
        ax[1].axhline(0, color="k", lw=0.6)
        ax[1].axvline(2 * np.pi / s["channel_width"], color="r", lw=0.6)
        ax[1].set_ylim(-0.05, max(0.01, 1.3 * np.nanmax(usf["s1_re"])))
        ax[1].set_xlabel("k sigma")
        ax[1].set_ylabel("growth rate / shear rate")
        u = s.get("usf", {})
        state = ("unstable for L > %.4g" % u["L_layering"]) if u.get("L_layering") else "stable at every L"
        ax[1].set_title(f"USF layering modes: {state}")
        ax[1].legend(fontsize=7)
    if spec is not None:
        couette_spectrum_panel(ax[2], spec, "Im s (2 sigma/U)^-1", "Re s",
                               "plane Couette: the 40 leading eigenvalues per k_x")
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "growth_rates.png"), dpi=110)
    plt.close(fig)


def lc_vs_e(out, s, fig_dir):
    d = load(out, "lc_vs_e.csv")
    if d is None:
        return
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ci, name in enumerate(["Jenkins-Richman chi", "printed chi (half)"]):
        a = ax[ci]
        for i, nu in enumerate(np.unique(d["nu"])):
            m = (d["chi_printed"] == ci) & (d["nu"] == nu)
            c = "C%d" % i
            a.semilogy(d["e"][m], d["L_hcs_shear"][m], color=c, label=f"nu = {nu:g}: HCS shear")
            a.semilogy(d["e"][m], d["L_hcs_heat"][m], color=c, ls="--", label="HCS heat")
            lu = np.where(d["L_usf_layering"][m] > 0, d["L_usf_layering"][m], np.nan)
            if np.isfinite(lu).any():
                a.semilogy(d["e"][m], lu, color=c, ls=":", lw=2, label="USF layering")
        a.axhline(s["channel_width"], color="k", lw=0.8)
        a.text(0.51, s["channel_width"] * 1.08, "the paper's Delta", fontsize=8)
        a.set_xlabel("e")
        a.set_title(f"L_c against e ({name})")
        a.set_ylim(5, 5e3)
    ax[0].set_ylabel("L_c / sigma")
    ax[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "critical_sizes.png"), dpi=110)
    plt.close(fig)


def stability_map(out, s, fig_dir):
    d = load(out, "stability_map.csv")
    if d is None:
        return
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ci, name in enumerate(["Jenkins-Richman chi", "printed chi (half)"]):
        m = d["chi_printed"] == ci
        nu, e = np.unique(d["nu"][m]), np.unique(d["e"][m])
        code = (d["hcs_shear_unstable"][m] + d["hcs_heat_unstable"][m] + 2 * d["usf_layering_unstable"][m])
        z = code.reshape(len(nu), len(e)).T
        im = ax[ci].pcolormesh(nu, e, z, shading="nearest", cmap="viridis", vmin=0, vmax=4)
        ax[ci].plot([s["nu"]], [s["e"]], "r*", ms=12)
        ax[ci].set_xlabel("nu")
        ax[ci].set_title(f"Delta = {s['channel_width']:g}: {name}")
    ax[0].set_ylabel("e")
    cb = fig.colorbar(im, ax=ax, ticks=[0, 1, 2, 3, 4])
    cb.ax.set_yticklabels(["all stable", "HCS shear", "HCS shear + heat", "+ USF layering (shear only)",
                           "HCS both + USF layering"], fontsize=7)
    fig.savefig(os.path.join(fig_dir, "stability_map.png"), dpi=110)
    plt.close(fig)


def couette(out, s, fig_dir):
    b = load(out, "couette_base.csv")
    modes = load(out, "couette_modes.csv")
    if b is None or modes is None:
        return
    fig, ax = plt.subplots(1, 2, figsize=(12, 4))
    ax[0].plot(b["y"], b["nu"], label="nu")
    ax0 = ax[0].twinx()
    ax0.plot(b["y"], b["theta"], "C1", label="theta")
    ax[0].set_xlabel("y / sigma")
    ax[0].set_ylabel("nu")
    ax0.set_ylabel("theta", color="C1")
    ax[0].set_title("plane Couette base (steady 1D hydro, Johnson-Jackson walls)")
    for kx in np.unique(modes["kx"])[:4]:
        m = (modes["kx"] == kx) & (modes["rank"] == 0)
        lab = "k_x = 0" if kx == 0 else "L_x = %.0f" % (2 * np.pi / kx)
        ax[1].plot(modes["y"][m], modes["nu"][m], label=lab)
    ax[1].set_xlabel("y / sigma")
    ax[1].set_ylabel("|delta nu| of the leading mode")
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "couette.png"), dpi=110)
    plt.close(fig)


def main():
    out = sys.argv[1]
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    fig_dir = os.path.join(out, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    growth_rates(out, s, fig_dir)
    lc_vs_e(out, s, fig_dir)
    stability_map(out, s, fig_dir)
    couette(out, s, fig_dir)


if __name__ == "__main__":
    main()
