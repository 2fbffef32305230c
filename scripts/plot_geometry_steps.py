"""The wagon's front contact force over the 1 mm x 1 m cosine dip at 30 m/s: the dip built into
the model (stepped exactly through its pieces) against the dip fed as an input held or linear
over each communication step (docs/track.md)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def series(rows, name):
    out = [(1e3 * float(r["time"]), 1e-3 * float(r[name])) for r in rows if r[name] != ""]
    return [x for x, _ in out], [y for _, y in out]


def main(csv_path, png_path):
    rows = list(csv.DictReader(open(csv_path)))
    fig, ax = plt.subplots(figsize=(9, 5))
    t, y = series(rows, "built_in_10us")
    ax.plot(t, y, "k", lw=1.2, label="dip built in, 10 us steps")
    t, y = series(rows, "built_in_1ms")
    ax.plot(t, y, "o", ms=6, mfc="none", mec="C0", mew=1.6,
            label="dip built in, 1 ms steps (exact at every step)")
    t, y = series(rows, "held_0.05ms")
    ax.plot(t, y, color="C3", lw=1.0, label="dip as an input held over each step, 0.05 ms")
    t, y = series(rows, "linear_1ms")
    ax.plot(t, y, "s-", color="C2", ms=3, lw=0.8, label="dip as an input linear over each step, 1 ms")
    ax.set_xlim(30, 110)
    ax.set_ylim(-60, 60)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("dynamic contact force, front wheel [kN]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.suptitle("Paper's wagon at 30 m/s over a 1 mm x 1 m cosine dip: the track geometry inside the\n"
                 "model is exact at any communication step (held at 1 ms: off the scale, +500 %)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
