#!/usr/bin/python3
"""Plots the CSV of examples/verdict_vs_model_order.cc: the worst Floquet exponent and S of the
Table 4.5 design and of the PID optimum against the number of retained modes, plain and
statically corrected bases, with the levitation limit alongside.

Usage: /usr/bin/python3 scripts/plot_verdict_vs_model_order.py verdict_vs_model_order.csv out.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(path, out):
    rows = list(csv.DictReader(open(path)))
    fig, axes = plt.subplots(3, 1, figsize=(7, 9), sharex=True)
    styles = {("table_4_5", "0"): ("C0", "o-", "Table 4.5, plain"),
              ("table_4_5", "1"): ("C0", "s--", "Table 4.5, corrected"),
              ("optimum", "0"): ("C1", "o-", "optimum, plain"),
              ("optimum", "1"): ("C1", "s--", "optimum, corrected")}
    for (design, corrected), (color, style, label) in styles.items():
        sel = [r for r in rows if r["design"] == design and r["static_correction"] == corrected]
        if not sel:
            continue
        modes = [int(r["modes"]) for r in sel]
        axes[0].plot(modes, [float(r["worst_exponent_per_s"]) for r in sel], style,
                     color=color, label=label)
        axes[1].plot(modes, [float(r["S"]) for r in sel], style, color=color, label=label)
        if design == "table_4_5":
            axes[2].plot(modes, [float(r["levitation_limit_A_m"]) for r in sel], style,
                         color="k", label="plain" if corrected == "0" else "corrected")
    axes[0].axhline(0.0, color="grey", lw=0.8)
    axes[0].set_ylabel("worst max Re λ over the box [1/s]")
    axes[0].legend(fontsize=8)
    axes[1].set_ylabel("robust stability index S")
    axes[2].set_ylabel("levitation limit k_p [A/m]")
    axes[2].set_xlabel("basis size (modes; a corrected basis counts its 6 static modes)")
    axes[2].legend(fontsize=8)
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.suptitle("Configuration I: verdict vs model order\n(each design over its own coarse box: 6 base speeds refined, 0 and 2500 N m, 0 and 8 deg)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
