"""Figure of the fitted beam receptances against the exact ones (docs/forced.md), from the CSV
of examples/fit_receptance.rs: magnitude of B under and between the wheels and at the probe,
exact (solid) and fitted (dashed), and the error relative to each function's value (floored at
1e-3 of its largest), with the fit's bound."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {
    "B0": "B(0): under a wheel",
    "BL": "B(L): leading wheel, trailing force",
    "BmL": "B(-L): trailing wheel, leading force",
    "Bp1": "B(xi_p - L_1): probe",
    "Bp2": "B(xi_p - L_2): probe",
}


def main(csv_path, png_path):
    lines = open(csv_path).read().splitlines()
    title = lines[0].lstrip("# ")
    rows = list(csv.DictReader(lines[1:]))
    f = [float(r["f_hz"]) for r in rows]
    fig, ax = plt.subplots(2, 1, figsize=(9, 8), sharex=True)
    for k, (name, label) in enumerate(LABELS.items()):
        ex = [complex(float(r[f"{name}_exact_re"]), float(r[f"{name}_exact_im"])) for r in rows]
        fi = [complex(float(r[f"{name}_fit_re"]), float(r[f"{name}_fit_im"])) for r in rows]
        top = max(abs(x) for x in ex)
        ax[0].loglog(f, [abs(x) for x in ex], color=f"C{k}", lw=2, label=label)
        ax[0].loglog(f, [abs(x) for x in fi], color="k", lw=0.8, ls="--")
        err = [abs(b - a) / max(abs(a), 1e-3 * top) for a, b in zip(ex, fi)]
        ax[1].loglog(f, err, color=f"C{k}", lw=1)
    ax[0].set_ylabel("|B| [m/N]")
    ax[0].legend(fontsize=8, title="exact (colour), fitted (dashed)", title_fontsize=8)
    ax[0].set_title(f"hardest set of 300 random ones: {title}", fontsize=9)
    ax[1].axhline(2e-3, color="k", lw=0.8, ls=":")
    ax[1].axvline(600, color="grey", lw=0.8, ls=":")
    ax[1].set_ylabel("relative error")
    ax[1].set_xlabel("frequency [Hz]")
    ax[1].text(0.12, 2.5e-3, "bound 2e-3 (validated to 600 Hz)", fontsize=8)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
