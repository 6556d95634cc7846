"""A scene stepped by hand from Python, its state read as numpy arrays between steps, and its
energies plotted against time.

    python examples/python/step_energies.py [--scene scenes/bar_bending.ron] [--plot FILE]

The cantilever bar of ``scenes/bar_bending.ron`` swings undamped: kinetic and strain energy
trade places and their sum stays (the balance). Needs matplotlib.
"""

import argparse
import pathlib

import numpy as np

import shellcrack

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", default=str(ROOT / "scenes/bar_bending.ron"))
    ap.add_argument("--plot", default="step_energies.png", help="the PNG to write")
    args = ap.parse_args()

    world = shellcrack.Scene.load(args.scene).world()
    print(world)
    tip = int(np.argmax(world.positions[:, 0]))  # an element at the free end
    t, tip_z, rows = [], [], []
    while not world.finished:
        world.step(100)
        t.append(world.time)
        tip_z.append(world.displacements[tip, 2])
        rows.append(world.energies())
    e = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    kinetic = e["kinetic_translational_J"] + e["kinetic_rotational_J"]
    strain = e["strain_axial_J"] + e["strain_bending_J"] + e["strain_torsion_J"]
    print(f"{world.steps} steps, largest relative balance error {np.abs(e['balance_error_rel']).max():.2e}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 5), dpi=110, sharex=True)
    ms = np.array(t) * 1e3
    a.plot(ms, kinetic * 1e6, label="kinetic")
    a.plot(ms, strain * 1e6, label="strain")
    a.plot(ms, (kinetic + strain) * 1e6, "k--", label="kinetic + strain")
    a.set(ylabel="energy [µJ]", title=f"{pathlib.Path(args.scene).name}, stepped by hand")
    a.set_ylim(0, 1.3 * float((kinetic + strain).max()) * 1e6)
    a.legend(loc="upper center", ncol=3, fontsize=8)
    a.grid(alpha=0.3)
    b.plot(ms, np.array(tip_z) * 1e3)
    b.set(xlabel="time [ms]", ylabel="tip deflection [mm]")
    b.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.plot)
    print(f"plot in {args.plot}")


if __name__ == "__main__":
    main()
