"""The bogie coach released from offsets: the general vehicle's closed-form free response
against the finite-element reference started from the same state (docs/vehicles.md)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    rows = list(csv.DictReader(open(csv_path)))
    col = lambda n: [float(r[n]) for r in rows]  # noqa: E731
    t = [1e3 * x for x in col("time")]
    fig, ax = plt.subplots(3, 1, figsize=(9, 8.5), sharex=True)
    for name, label in [("carbody_z", "carbody"), ("bogie1_z", "bogie 1")]:
        ax[0].plot(t, [1e3 * x for x in col(f"closed_{name}")], lw=2.2, label=f"{label}, closed form")
        ax[0].plot(t, [1e3 * x for x in col(f"fe_{name}")], "--", label=f"{label}, finite elements")
    ax[0].set_ylabel("bounce from static equilibrium (down) [mm]")
    ax[0].legend(fontsize=8, ncol=2)
    for j in (1, 2, 4):
        ax[1].plot(t, [1e-3 * f for f in col(f"closed_F{j}")], lw=2.2, label=f"contact{j}.F, closed form")
        ax[1].plot(t, [1e-3 * f for f in col(f"fe_F{j}")], "--", label=f"contact{j}.F, finite elements")
    ax[1].set_ylabel("contact force [kN]")
    ax[1].legend(fontsize=8, ncol=2)
    for j in (1, 2, 3, 4):
        diff = [a - b for a, b in zip(col(f"fe_F{j}"), col(f"closed_F{j}"))]
        ax[2].plot(t, diff, label=f"contact{j}")
    ax[2].set_ylabel("finite elements - closed form [N]")
    ax[2].set_xlabel("time [ms]")
    ax[2].legend(fontsize=8, ncol=4)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("Bogie coach at 30 m/s released (carbody +10 mm, bogie 1 pitched 5 mrad,\n"
                 "wheelset 1 rising at 0.1 m/s): closed form against finite elements", fontsize=10)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
