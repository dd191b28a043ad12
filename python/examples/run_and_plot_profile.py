"""Run the paper's DEM from Python and plot a coarse-grained profile across the channel.

    PYTHONPATH=build/release/python /usr/bin/python3 python/examples/run_and_plot_profile.py \
        --out out/example-profile --t-end 20

Runs configs/paper.toml (5000 disks) to --t-end with granshear.Run (the files of `granshear dem`
in --out), then draws nu, u_x and theta across the channel at t_end twice: the profile the run
wrote (averaged over fields.window) and the profile of the final state alone, coarse-grained from
Python (granshear.fields.profile).  Writes --out/profile.png and prints the centre values.
"""
import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import granshear  # noqa: E402
from granshear import fields  # noqa: E402

SOURCE = Path(__file__).resolve().parents[2]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out/example-profile"))
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--set", action="append", default=[], help="extra key=value overrides")
    a = ap.parse_args(argv)
    sets = [f"run.t_end={a.t_end:g}", f"fields.times=[{a.t_end:g}]", "run.threads=1"] + a.set
    cfg = granshear.Config.load(str(SOURCE / "configs" / "paper.toml"), sets=sets)
    run = granshear.Run(cfg, str(a.out), force=True)
    run.run()
    written = fields.read_run(str(a.out))["profiles"][a.t_end]
    now = fields.profile(run.simulation)

    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4), sharex=True)
    for ax, key, label in zip(axes, ("nu", "u_x", "theta"), ("nu", "u_x (U/2)", "theta")):
        ax.plot(written["y"], written[key], label=f"run's profile (window around t = {a.t_end:g})")
        ax.plot(now["y"], now[key], lw=0.8, alpha=0.7, label="final state (Python)")
        ax.set_xlabel("y (sigma)")
        ax.set_ylabel(label)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{run.simulation.n_particles} disks, t = {run.simulation.time:g}")
    fig.tight_layout()
    fig.savefig(a.out / "profile.png", dpi=100)
    mid = len(written["y"]) // 2
    print(f"t = {run.simulation.time:g}: nu(0) = {written['nu'][mid]:.4f}, "
          f"theta(0) = {written['theta'][mid]:.4f}; figure {a.out / 'profile.png'}")
    return written


if __name__ == "__main__":
    main()
