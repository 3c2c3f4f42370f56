#!/usr/bin/python3
"""Error against run time (log-log) from the CSV of `csgrt check`.

Usage: /usr/bin/python3 plot_check.py CHECK.csv OUT.png
(`csgrt check` embeds this script and runs it itself; Debian's python3-matplotlib.)
The error of every method is measured against csgrt's analytic spans; csgrt-analytic itself is
the dashed vertical line at its run time.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    panels = [("mean_symdiff_vs_analytic", "mean |symmetric difference| per ray"),
              ("max_error_vs_analytic", "largest endpoint error")]
    styles = {"nef": ("o-", "tab:red"), "csgrt-polyhedral": ("s-", "tab:blue")}
    for ax, (column, label) in zip(axes, panels):
        for method, (marker, color) in styles.items():
            pts = [(float(r["seconds"]), float(r[column]), r["level"], int(r["facets"]))
                   for r in rows if r["method"] == method and float(r[column]) > 0]
            if not pts:
                continue
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker, color=color, label=method)
            for x, y, level, facets in pts:
                ax.annotate(f"L{level} ({facets} f)", (x, y), textcoords="offset points",
                            xytext=(4, 4), fontsize=7, color=color)
        for r in rows:
            if r["method"] == "csgrt-analytic":
                ax.axvline(float(r["seconds"]), color="tab:green", linestyle="--",
                           label="csgrt-analytic (exact)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("seconds (all work for the rays)")
        ax.set_ylabel(label + " (world length)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="lower left")
    n = next((r["rays"] for r in rows), "?")
    fig.suptitle(f"csgrt check: error against run time, {n} rays")
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_check.py CHECK.csv OUT.png")
    main(sys.argv[1], sys.argv[2])
