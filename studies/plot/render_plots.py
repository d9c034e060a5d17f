#!/usr/bin/python3
"""Render the plots a study asked for (plots.json) from its CSV tables.

Usage: /usr/bin/python3 render_plots.py OUTPUT_DIR/plots.json [--format svg|pdf]

Needs Debian's python3-matplotlib and python3-numpy (seen by /usr/bin/python3). The C++ side
checks for them first and reports "plots skipped" when absent, so a study never fails here.
Every plot is written as the PNG named by `file`; --format also writes it as SVG or PDF beside
it (same name, that extension).

Each entry of plots.json (libdesign/include/design/study/output.h, PlotSpec, is the schema):
  file, title, kind, csv, x, y (list), xlabel, ylabel, x_scale, y_scales, labels, styles,
  markers, vlines, hlines, vbands, logx, logy, and per kind:
  line | scatter   curves of y over x; y_csv (per y column, "" = csv): a series from another
                  table with its own x samples (the same x column), e.g. two designs' sweeps;
                  symlog_y (a threshold): y linear within ±threshold, logarithmic beyond.
  heatmap         y = [row column, value column] on the (x, row) grid. clabel, cmap, vmin, vmax;
                  nan_label (NaN cells grey, with this legend); categories (a categorical map:
                  [{value, label, color}], a legend instead of a colour bar, every category
                  listed whether present or not); center (a signed quantity: diverging map
                  centred on this value, TwoSlopeNorm). Log axes place cells at their true
                  positions (edges at geometric midpoints). facet (a column): one panel per
                  distinct value, stacked, on one colour scale, titled by facet_label (a format
                  template, e.g. "torque {:g} N m", of the value times facet_scale); a marker
                  with a "facet" value (the column's own units) is drawn on that panel only.
                  mark_samples: a dot at every sample, the outer cells ending at the outermost
                  samples (the map covers the sampled box only).
  campbell        y = branch frequency columns; whirl = forward-index columns (> 0 forward,
                  < 0 backward), damping = damping-ratio columns, overdamped_ratio (points at or
                  above it are left out); orders = [{column, label}] running-speed lines,
                  labelled where they leave the plot; vbands for the operating range. Without
                  whirl columns every branch is drawn alike (purple, "whirl not resolved").
  complex_plane   x = real part, y = [imaginary part]; the unit circle drawn, points outside it
                  (|z| >= 1) marked unstable.
  mode_shape      y = shapes in the first plane, y2 = the same modes in the second plane (one
                  panel each, y2label); stations = [{x, kind: bearing | amb | joint | ...,
                  label}] marked on the axis of both panels.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors  # noqa: E402
import matplotlib.patches  # noqa: E402
import matplotlib.ticker  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# Fixed colours keep the meaning of a colour the same in every plot (and let the tests find it).
FORWARD_COLOR = "#1f77b4"  # forward whirl
BACKWARD_COLOR = "#d62728"  # backward whirl
OTHER_WHIRL_COLOR = "#7f7f7f"  # mixed / not lateral
UNCLASSIFIED_COLOR = "#9467bd"  # modes drawn without whirl columns
BAND_COLOR = "#2ca02c"  # operating range (drawn translucent)
STABLE_POINT_COLOR = "#1f77b4"
UNSTABLE_POINT_COLOR = "#d62728"
STATION_STYLE = {  # marker, colour per station kind on mode-shape plots (none of the mode colours)
    "bearing": ("^", "#000080"),
    "amb": ("s", "#ff00ff"),
    "joint": ("D", "#008080"),
}


def read_csv(path):
    """The table as {column: float array}; '# ' lines before the header are comments."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(ln for ln in f if not ln.startswith("#")) if r]
    header = [h.strip() for h in rows[0]]
    data = np.array([[float(v) for v in r] for r in rows[1:]], dtype=float)
    if data.size == 0:
        data = np.zeros((0, len(header)))
    return {name: data[:, i] for i, name in enumerate(header)}


def decorate(ax, spec):
    for b in spec.get("vbands", []):
        ax.axvspan(b["lo"], b["hi"], color=b.get("color", BAND_COLOR), alpha=b.get("alpha", 0.15),
                   linewidth=0, label=b.get("label"))
    for m in spec.get("markers", []):
        ax.plot(m["x"], m["y"], marker=m.get("marker", "*"), markersize=m.get("size", 9),
                linestyle="none", color=m.get("color", "red"), label=m.get("label"),
                markerfacecolor=m.get("face", m.get("color", "red")),
                markeredgecolor=m.get("edge", m.get("color", "red")), zorder=5)
    for v in spec.get("vlines", []):
        ax.axvline(v["value"], color=v.get("color", "gray"), linestyle="--", linewidth=0.8)
        if v.get("label"):
            ax.annotate(v["label"], (v["value"], 1.0), xycoords=("data", "axes fraction"),
                        rotation=90, va="top", ha="right", fontsize=7, color="gray")
    for h in spec.get("hlines", []):
        ax.axhline(h["value"], color=h.get("color", "gray"), linestyle=h.get("style", ":"),
                   linewidth=h.get("width", 0.8))
        if h.get("label"):
            left = h.get("label_at") == "left"  # two lines close together: one label each side
            ax.annotate(h["label"], (0.0 if left else 1.0, h["value"]),
                        xycoords=("axes fraction", "data"), va="bottom",
                        ha="left" if left else "right", fontsize=7, color=h.get("color", "gray"))


def cell_edges(centres, log):
    """Edges of cells centred on sorted `centres`: midpoints (geometric on a log axis)."""
    c = np.log10(centres) if log else np.asarray(centres, dtype=float)
    if len(c) == 1:
        e = np.array([c[0] - 0.5, c[0] + 0.5])
    else:
        mid = 0.5 * (c[1:] + c[:-1])
        e = np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])
    return 10.0 ** e if log else e


def heatmap_colours(spec, values):
    """(cmap, norm, colour-bar ticks or None, categories or None) for the map's `values` (all
    panels of a faceted map: one colour scale for all of them)."""
    nan_label = spec.get("nan_label")
    categories = spec.get("categories")
    if categories:
        # One flat colour per category, bounds half-way between the category values.
        cats = sorted(categories, key=lambda c: c["value"])
        levels = np.array([c["value"] for c in cats], dtype=float)
        cmap = matplotlib.colors.ListedColormap([c["color"] for c in cats])
        bounds = np.concatenate([[levels[0] - 0.5], 0.5 * (levels[1:] + levels[:-1]),
                                 [levels[-1] + 0.5]])
        if nan_label:
            cmap.set_bad("lightgray")
        return cmap, matplotlib.colors.BoundaryNorm(bounds, cmap.N), None, cats
    center = spec.get("center")
    cmap = matplotlib.colormaps[spec.get("cmap", "RdBu_r" if center is not None
                                         else "viridis")].copy()
    if nan_label:
        cmap.set_bad("lightgray")
    finite = values[np.isfinite(values)]
    if center is not None:
        # A signed quantity: the centre value neutral, each side scaled to its own extreme.
        lo = spec.get("vmin", float(finite.min()) if finite.size else center - 1.0)
        hi = spec.get("vmax", float(finite.max()) if finite.size else center + 1.0)
        span = max(abs(lo - center), abs(hi - center), 1e-300)
        lo = min(lo, center - 1e-6 * span)
        hi = max(hi, center + 1e-6 * span)
        norm = matplotlib.colors.TwoSlopeNorm(vcenter=center, vmin=lo, vmax=hi)
        # Each half of the bar spans its own range: ticks at the ends, halves and centre
        # (the default locator leaves the shorter-ranged half bare).
        return cmap, norm, [lo, 0.5 * (lo + center), center, 0.5 * (center + hi), hi], None
    lo = spec.get("vmin", float(finite.min()) if finite.size else None)
    hi = spec.get("vmax", float(finite.max()) if finite.size else None)
    return cmap, matplotlib.colors.Normalize(vmin=lo, vmax=hi), None, None


def heatmap_cells(ax, spec, xs, ys, vs, cmap, norm):
    """The (x, row) grid of one panel; returns the mesh and whether a cell is NaN."""
    ux, uy = np.unique(xs), np.unique(ys)
    grid = np.full((len(uy), len(ux)), np.nan)
    grid[np.searchsorted(uy, ys), np.searchsorted(ux, xs)] = vs
    ex = cell_edges(ux, spec.get("logx", False))
    ey = cell_edges(uy, spec.get("logy", False))
    samples = spec.get("mark_samples", False)
    if samples:
        # The map covers the sampled box only: the outer cells end at the outermost samples.
        for e, u in ((ex, ux), (ey, uy)):
            if len(u) > 1:
                e[0], e[-1] = u[0], u[-1]
    mesh = ax.pcolormesh(ex, ey, np.ma.masked_invalid(grid), cmap=cmap, norm=norm)
    if samples:
        ax.plot(xs, ys, linestyle="none", marker=".", markersize=2.5, color="black", zorder=4)

    def limits(e, log):
        if not samples:
            return e[0], e[-1]
        # A white margin, so that samples and markers on the box's edges stay visible.
        a, b = (np.log10(e[0]), np.log10(e[-1])) if log else (e[0], e[-1])
        a, b = a - 0.02 * (b - a), b + 0.02 * (b - a)
        return (10.0 ** a, 10.0 ** b) if log else (a, b)

    ax.set_xlim(*limits(ex, spec.get("logx", False)))
    ax.set_ylim(*limits(ey, spec.get("logy", False)))
    return mesh, bool(np.isnan(grid).any())


def heatmap_legend_patches(ax, spec, cats, any_nan):
    for c in cats or []:
        ax.add_patch(matplotlib.patches.Rectangle((0, 0), 0, 0, facecolor=c["color"],
                                                  edgecolor="black", linewidth=0.5,
                                                  label=c["label"]))
    if spec.get("nan_label") and any_nan:
        ax.add_patch(matplotlib.patches.Rectangle((0, 0), 0, 0, facecolor="lightgray",
                                                  label=spec["nan_label"]))


def colour_bar(fig, mesh, axes, spec, ticks):
    bar = fig.colorbar(mesh, ax=axes, label=spec.get("clabel", spec["y"][1]))
    if ticks is not None:
        bar.set_ticks(ticks, labels=["%.3g" % t for t in ticks])


def heatmap(fig, ax, spec, xs, table, scales):
    ys = table[spec["y"][0]] * scales[0]
    vs = table[spec["y"][1]] * (scales[1] if len(scales) > 1 else 1.0)
    cmap, norm, ticks, cats = heatmap_colours(spec, vs)
    mesh, any_nan = heatmap_cells(ax, spec, xs, ys, vs, cmap, norm)
    if not cats:
        colour_bar(fig, mesh, ax, spec, ticks)
    heatmap_legend_patches(ax, spec, cats, any_nan)


def faceted_heatmap(spec, folder, table, xs, scales, vector_format):
    """One heatmap panel per distinct value of the `facet` column (stacked, the x axis shared),
    all on one colour scale with one colour bar. Markers with a "facet" value are drawn on that
    panel only; lines and bands on every panel."""
    facet = table[spec["facet"]]
    levels = np.unique(facet[np.isfinite(facet)])
    ys = table[spec["y"][0]] * scales[0]
    vs = table[spec["y"][1]] * (scales[1] if len(scales) > 1 else 1.0)
    fig, axes = plt.subplots(len(levels), 1, sharex=True, squeeze=False, layout="constrained",
                             figsize=(7.0, 1.2 + 2.1 * len(levels)), dpi=130)
    axes = list(axes[:, 0])
    cmap, norm, ticks, cats = heatmap_colours(spec, vs)
    any_nan = False
    template = spec.get("facet_label", spec["facet"] + " = {:g}")
    for ax, level in zip(axes, levels):
        sel = facet == level
        if spec.get("logx"):
            ax.set_xscale("log")
        if spec.get("logy"):
            ax.set_yscale("log")
        mesh, nan_here = heatmap_cells(ax, spec, xs[sel], ys[sel], vs[sel], cmap, norm)
        any_nan |= nan_here
        panel = dict(spec)
        panel["markers"] = [m for m in spec.get("markers", [])
                            if "facet" not in m or m["facet"] == level]
        decorate(ax, panel)
        ax.set_title(template.format(level * spec.get("facet_scale", 1.0)), fontsize=9)
        ax.set_ylabel(spec.get("ylabel", ""))
    axes[-1].set_xlabel(spec.get("xlabel", spec["x"]))
    if not cats:
        colour_bar(fig, mesh, axes, spec, ticks)
    heatmap_legend_patches(axes[0], spec, cats, any_nan)
    # One legend for all panels, above the top one at the right (inside, it would hide cells
    # or the very markers it explains).
    handles, labels = [], []
    for ax in axes:
        for h, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(h)
                labels.append(label)
    if handles:
        axes[0].legend(handles, labels, fontsize=7, loc="lower right", bbox_to_anchor=(1.0, 1.0),
                       framealpha=0.85, borderaxespad=0.2, ncol=min(len(handles), 3))
    fig.suptitle(spec.get("title", ""), fontsize=10)
    save(fig, folder, spec["file"], vector_format)


def campbell(ax, spec, xs, table):
    limit = spec.get("overdamped_ratio", math.inf)
    # Without whirl columns (modes whose whirl was not resolved) every branch is one class.
    classified = bool(spec.get("whirl"))
    whirls = spec.get("whirl") or [None] * len(spec["y"])
    dampings = spec.get("damping") or [None] * len(spec["y"])
    drawn = {"forward": False, "backward": False, "other": False, "unclassified": False}
    omitted = 0
    top = 0.0
    for name, wname, dname in zip(spec["y"], whirls, dampings):
        f = table[name].astype(float)
        keep = np.isfinite(f)
        if dname is not None:
            keep &= table[dname] < limit
        if not keep.any():
            omitted += 1
            continue
        top = max(top, float(np.nanmax(f[keep])))
        fi = table[wname] if wname is not None else np.zeros_like(f)
        classes = ((("forward", fi > 0, FORWARD_COLOR, "-"),
                    ("backward", fi < 0, BACKWARD_COLOR, "--"),
                    ("other", fi == 0, OTHER_WHIRL_COLOR, ":")) if classified else
                   (("unclassified", np.ones_like(f, dtype=bool), UNCLASSIFIED_COLOR, "-"),))
        # Each class drawn where it holds (a segment joins two samples of that class).
        for cls, sel, color, style in classes:
            mask = keep & sel
            if not mask.any():
                continue
            # Joined to the next sample as well, so that a change of whirl leaves no gap.
            mask = keep & (mask | np.concatenate([[False], mask[:-1]]))
            ax.plot(xs, np.where(mask, f, np.nan), style, color=color, linewidth=1.3,
                    marker="." if mask.sum() == 1 else None)
            drawn[cls] = True
    for cls, color, style, label in (("forward", FORWARD_COLOR, "-", "forward whirl"),
                                     ("backward", BACKWARD_COLOR, "--", "backward whirl"),
                                     ("other", OTHER_WHIRL_COLOR, ":", "mixed / not lateral"),
                                     ("unclassified", UNCLASSIFIED_COLOR, "-",
                                      "modes (whirl not resolved)")):
        if drawn[cls]:
            ax.plot([], [], style, color=color, label=label)
    if omitted:
        ax.plot([], [], " ", label="%d overdamped branch(es) left out" % omitted)
    if top <= 0:
        top = 1.0
    ax.set_ylim(0, 1.08 * top)
    ax.set_xlim(float(np.min(xs)), float(np.max(xs)))
    for order in spec.get("orders", []):
        yo = table[order["column"]]
        ax.plot(xs, yo, color="black", linestyle=(0, (4, 3)), linewidth=0.7)
        # The label where the line leaves the plot: at the top edge or at the right end.
        inside = np.nonzero(yo <= 1.08 * top)[0]
        if inside.size == 0:
            continue
        i = inside[-1]
        ax.annotate(order.get("label", order["column"]), (xs[i], yo[i]), fontsize=7,
                    xytext=(-2, -2), textcoords="offset points", ha="right", va="top",
                    bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.8))


def complex_plane(ax, spec, xs, table):
    t = np.linspace(0, 2 * np.pi, 721)
    ax.plot(np.cos(t), np.sin(t), color="0.35", linewidth=0.9, label="unit circle")
    ys = table[spec["y"][0]] * (spec.get("y_scales") or [1.0])[0]
    outside = np.hypot(xs, ys) >= 1.0
    ax.scatter(xs[~outside], ys[~outside], s=22, color=STABLE_POINT_COLOR, zorder=4,
               label=spec.get("inside_label", "|μ| < 1"))
    if outside.any():
        ax.scatter(xs[outside], ys[outside], s=30, marker="x", color=UNSTABLE_POINT_COLOR,
                   zorder=4, label=spec.get("outside_label", "|μ| ≥ 1 (unstable)"))
    ax.axhline(0, color="0.7", linewidth=0.5)
    ax.axvline(0, color="0.7", linewidth=0.5)
    r = max(1.1, 1.05 * float(np.max(np.hypot(xs, ys)))) if xs.size else 1.1
    ax.set_xlim(-r, r)
    ax.set_ylim(-r, r)
    ax.set_aspect("equal")


def mode_shape(fig, spec, xs, table, scales, labels):
    axes = fig.subplots(2, 1, sharex=True)
    planes = ((axes[0], spec["y"], spec.get("ylabel", "")),
              (axes[1], spec.get("y2", []), spec.get("y2label", "")))
    for ax, names, ylabel in planes:
        for k, name in enumerate(names):
            ax.plot(xs, table[name] * scales[k % len(scales)], linewidth=1.3,
                    color="C%d" % k, label=labels[k] if k < len(labels) else name)
        ax.axhline(0, color="0.6", linewidth=0.5)
        seen = set()
        for s in spec.get("stations", []):
            marker, color = STATION_STYLE.get(s.get("kind"), ("o", "black"))
            label = s.get("label", s.get("kind"))
            ax.axvline(s["x"], color=color, linewidth=0.5, alpha=0.4)
            ax.plot(s["x"], 0.0, marker=marker, color=color, markersize=8, linestyle="none",
                    markeredgecolor="black", markeredgewidth=0.5, zorder=5,
                    label=None if label in seen else label)
            seen.add(label)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2, loc="best", framealpha=0.85)
    axes[0].set_title(spec.get("title", ""), fontsize=10)
    axes[1].set_xlabel(spec.get("xlabel", spec["x"]))
    return axes


def symlog_axis(ax, threshold):
    """A y axis linear within ±threshold (three decades' length each side) and logarithmic
    beyond, with plain ticks in the linear part and one per decade outside it."""
    ax.set_yscale("symlog", linthresh=threshold, linscale=3.0)
    lo, hi = ax.get_ylim()
    ticks = [v for v in matplotlib.ticker.MaxNLocator(5).tick_values(max(lo, -threshold),
                                                                     min(hi, threshold))
             if lo <= v <= hi and abs(v) <= threshold]
    k = math.floor(math.log10(threshold)) + 1
    while 10.0 ** k <= max(abs(lo), abs(hi)):
        ticks += [v for v in (-10.0 ** k, 10.0 ** k) if lo <= v <= hi]
        k += 1
    ax.set_yticks(sorted(ticks))
    ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.yaxis.set_minor_locator(matplotlib.ticker.NullLocator())


def render(spec, folder, vector_format=None):
    table = read_csv(os.path.join(folder, spec["csv"]))
    kind = spec.get("kind", "line")
    xs = table[spec["x"]] * spec.get("x_scale", 1.0)
    scales = spec.get("y_scales") or [1.0] * len(spec["y"])
    labels = spec.get("labels") or spec["y"]
    if kind == "heatmap" and spec.get("facet"):
        faceted_heatmap(spec, folder, table, xs, scales, vector_format)
        return
    if kind == "mode_shape":
        fig = plt.figure(figsize=(7.0, 6.2), dpi=130)
        mode_shape(fig, spec, xs, table, scales, labels)
        fig.tight_layout()
        save(fig, folder, spec["file"], vector_format)
        return
    fig, ax = plt.subplots(figsize=(7.0, 4.6) if kind != "complex_plane" else (5.6, 5.2),
                           dpi=130)
    if spec.get("logy"):
        ax.set_yscale("log")
    if spec.get("logx"):
        ax.set_xscale("log")
    if kind == "heatmap":
        heatmap(fig, ax, spec, xs, table, scales)
    elif kind == "campbell":
        campbell(ax, spec, xs, table)
    elif kind == "complex_plane":
        complex_plane(ax, spec, xs, table)
    else:
        styles = spec.get("styles") or [""] * len(spec["y"])
        styles = styles + [""] * (len(spec["y"]) - len(styles))
        # A series may come from another table (y_csv: its own x samples, same x column).
        sources = spec.get("y_csv") or [""] * len(spec["y"])
        sources = sources + [""] * (len(spec["y"]) - len(sources))
        tables = {"": table}
        for source in sources:
            if source not in tables:
                tables[source] = read_csv(os.path.join(folder, source))
        for name, scale, label, style, source in zip(spec["y"], scales, labels, styles, sources):
            own = tables[source]
            xo = xs if source == "" else own[spec["x"]] * spec.get("x_scale", 1.0)
            ys = own[name] * scale
            if kind == "scatter":
                ax.scatter(xo, ys, s=8, label=label)
            elif style:
                ax.plot(xo, ys, style, label=label, linewidth=0.8)
            else:
                ax.plot(xo, ys, label=label, linewidth=1.4)
    decorate(ax, spec)
    if spec.get("symlog_y") is not None and kind in ("line", "scatter"):
        symlog_axis(ax, spec["symlog_y"])
    handles, _ = ax.get_legend_handles_labels()
    if handles and (kind in ("heatmap", "campbell", "complex_plane") or len(spec["y"]) > 1
                    or spec.get("markers") or spec.get("vbands")):
        if kind == "heatmap" and spec.get("categories"):
            # Outside the axes, where a colour bar would sit: it must not hide cells.
            ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.9)
        else:
            ax.legend(fontsize=7, loc="best", framealpha=0.85,
                      ncol=2 if len(handles) > 6 else 1)
    ax.set_xlabel(spec.get("xlabel", spec["x"]))
    ax.set_ylabel(spec.get("ylabel", ""))
    ax.set_title(spec.get("title", ""), fontsize=10)
    ax.grid(True, alpha=0.3)
    if spec.get("logx") or spec.get("logy"):
        ax.grid(True, which="minor", alpha=0.1)
    fig.tight_layout()
    save(fig, folder, spec["file"], vector_format)


def save(fig, folder, name, vector_format):
    fig.savefig(os.path.join(folder, name))
    if vector_format:
        fig.savefig(os.path.join(folder, os.path.splitext(name)[0] + "." + vector_format))
    plt.close(fig)


def main(argv):
    args = argv[1:]
    vector_format = None
    if len(args) == 3 and args[1] == "--format" and args[2] in ("svg", "pdf"):
        vector_format = args[2]
        args = args[:1]
    if len(args) != 1:
        print(__doc__)
        return 2
    path = args[0]
    folder = os.path.dirname(os.path.abspath(path))
    with open(path) as f:
        specs = json.load(f)
    failed = 0
    for spec in specs:
        try:
            render(spec, folder, vector_format)
            print("wrote", spec["file"])
        except Exception as e:  # one bad plot must not hide the others
            failed += 1
            print("failed", spec.get("file"), ":", e, file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
