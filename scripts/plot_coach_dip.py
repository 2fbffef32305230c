"""The bogie coach over a 1 mm x 1 m cosine dip at 30 m/s: the general forced model against the
finite-element reference (docs/vehicles.md)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    rows = list(csv.DictReader(open(csv_path)))
    col = lambda n: [float(r[n]) for r in rows]  # noqa: E731
    t = [1e3 * x for x in col("time")]
    fig, ax = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for j in (1, 2, 3, 4):
        ax[0].plot(t, [1e-3 * f for f in col(f"closed_F{j}")], lw=2.2,
                   label=f"contact{j}.F, forced model")
        ax[0].plot(t, [1e-3 * f for f in col(f"fe_F{j}")], "k--", lw=0.9,
                   label="finite elements" if j == 1 else None)
        diff = [a - b for a, b in zip(col(f"fe_F{j}"), col(f"closed_F{j}"))]
        ax[1].plot(t, diff, label=f"contact{j}")
    ax[0].set_ylabel("dynamic contact force [kN]")
    ax[0].legend(fontsize=8, ncol=3)
    ax[1].set_ylabel("finite elements - forced model [N]")
    ax[1].set_xlabel("time [ms]")
    ax[1].legend(fontsize=8, ncol=4)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("Bogie coach at 30 m/s over a 1 mm x 1 m cosine dip: the general forced model\n"
                 "(fitted continuum, exact steps) against finite elements", fontsize=10)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
