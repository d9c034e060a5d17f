#!/usr/bin/python3
"""Render the PNG plots a study asked for (plots.json) from its CSV tables.

Usage: /usr/bin/python3 render_plots.py OUTPUT_DIR/plots.json

Needs Debian's python3-matplotlib and python3-numpy (seen by /usr/bin/python3). The C++ side
checks for them first and reports "plots skipped" when absent, so a study never fails here.
Each entry of plots.json: file, title, kind (line | scatter | heatmap), csv, x, y (list),
xlabel, ylabel, x_scale, y_scales, labels, clabel, markers, vlines, hlines, logy, logx, and for
heatmaps vmin, vmax (fixed colour range) and nan_label (NaN cells grey, with this legend).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path) as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    header = lines[0].strip().split(",")
    data = np.array([[float(v) for v in ln.strip().split(",")] for ln in lines[1:] if ln.strip()])
    if data.size == 0:
        data = np.zeros((0, len(header)))
    return {name: data[:, i] for i, name in enumerate(header)}


def decorate(ax, spec):
    for m in spec.get("markers", []):
        ax.plot(m["x"], m["y"], marker=m.get("marker", "*"), markersize=m.get("size", 9),
                linestyle="none", color=m.get("color", "red"), label=m.get("label"),
                markerfacecolor=m.get("face", m.get("color", "red")))
    for v in spec.get("vlines", []):
        ax.axvline(v["value"], color=v.get("color", "gray"), linestyle="--", linewidth=0.8)
        if v.get("label"):
            ax.annotate(v["label"], (v["value"], 1.0), xycoords=("data", "axes fraction"),
                        rotation=90, va="top", ha="right", fontsize=7, color="gray")
    for h in spec.get("hlines", []):
        ax.axhline(h["value"], color=h.get("color", "gray"), linestyle=":", linewidth=0.8)
        if h.get("label"):
            ax.annotate(h["label"], (1.0, h["value"]), xycoords=("axes fraction", "data"),
                        va="bottom", ha="right", fontsize=7, color="gray")


def render(spec, folder):
    table = read_csv(os.path.join(folder, spec["csv"]))
    fig, ax = plt.subplots(figsize=(7.0, 4.6), dpi=130)
    xs = table[spec["x"]] * spec.get("x_scale", 1.0)
    kind = spec.get("kind", "line")
    scales = spec.get("y_scales") or [1.0] * len(spec["y"])
    labels = spec.get("labels") or spec["y"]
    if kind == "heatmap":
        yname, vname = spec["y"][0], spec["y"][1]
        ys = table[yname] * scales[0]
        vs = table[vname] * (scales[1] if len(scales) > 1 else 1.0)
        ux, uy = np.unique(xs), np.unique(ys)
        grid = np.full((len(uy), len(ux)), np.nan)
        ix = np.searchsorted(ux, xs)
        iy = np.searchsorted(uy, ys)
        grid[iy, ix] = vs
        cmap = matplotlib.colormaps[spec.get("cmap", "viridis")].copy()
        nan_label = spec.get("nan_label")
        if nan_label:
            cmap.set_bad("lightgray")
        mesh = ax.pcolormesh(ux, uy, np.ma.masked_invalid(grid), shading="nearest", cmap=cmap,
                             vmin=spec.get("vmin"), vmax=spec.get("vmax"))
        fig.colorbar(mesh, ax=ax, label=spec.get("clabel", vname))
        if nan_label and np.isnan(grid).any():
            ax.add_patch(matplotlib.patches.Rectangle((0, 0), 0, 0, facecolor="lightgray",
                                                      label=nan_label))
    else:
        styles = spec.get("styles") or [""] * len(spec["y"])
        styles = styles + [""] * (len(spec["y"]) - len(styles))
        for name, scale, label, style in zip(spec["y"], scales, labels, styles):
            ys = table[name] * scale
            if kind == "scatter":
                ax.scatter(xs, ys, s=8, label=label)
            elif style:
                ax.plot(xs, ys, style, label=label, linewidth=0.8)
            else:
                ax.plot(xs, ys, label=label, linewidth=1.4)
        if len(spec["y"]) > 1:
            ax.legend(fontsize=7, ncol=2 if len(spec["y"]) > 6 else 1)
    if spec.get("logy"):
        ax.set_yscale("log")
    if spec.get("logx"):
        ax.set_xscale("log")
    decorate(ax, spec)
    if spec.get("markers") and kind != "heatmap" and len(spec["y"]) <= 1:
        ax.legend(fontsize=8)
    if kind == "heatmap" and (spec.get("markers") or spec.get("nan_label")):
        ax.legend(fontsize=7, loc="best", framealpha=0.85)
    ax.set_xlabel(spec.get("xlabel", spec["x"]))
    ax.set_ylabel(spec.get("ylabel", ""))
    ax.set_title(spec.get("title", ""), fontsize=10)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, spec["file"]))
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    path = sys.argv[1]
    folder = os.path.dirname(os.path.abspath(path))
    with open(path) as f:
        specs = json.load(f)
    failed = 0
    for spec in specs:
        try:
            render(spec, folder)
            print("wrote", spec["file"])
        except Exception as e:  # one bad plot must not hide the others
            failed += 1
            print("failed", spec.get("file"), ":", e, file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
