#!/usr/bin/python3
"""Draws docs/figures/ncv-conventions.png: the sign conventions of the NCV coupling chain.

Run with Debian's python (it has matplotlib):  /usr/bin/python3 docs/figures/ncv_conventions.py
"""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Arc, FancyArrowPatch  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def arrow(ax, p, q, color="k", lw=1.5, text=None, offset=(0.0, 0.0), ha="left", va="bottom"):
    ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=12, color=color, lw=lw))
    if text:
        ax.text(q[0] + offset[0], q[1] + offset[1], text, color=color, ha=ha, va=va, fontsize=10)


def angle_arc(ax, centre, radius, a0, a1, text, color="C3", text_r=1.25):
    lo, hi = sorted((a0, a1))
    ax.add_patch(Arc(centre, 2 * radius, 2 * radius, theta1=math.degrees(lo),
                     theta2=math.degrees(hi), color=color, lw=1.2))
    am = 0.5 * (a0 + a1)
    ax.text(centre[0] + text_r * radius * math.cos(am), centre[1] + text_r * radius * math.sin(am),
            text, color=color, ha="center", va="center", fontsize=10)


def chain_view(ax, title, plane_axis, names, angles_deg, slope_name):
    """Side/top view: shafts as thick lines with the joint misalignments as tilts."""
    ax.set_title(title, fontsize=11)
    x, y, heading = 0.0, 0.0, 0.0
    lengths = [1.2, 2.4, 2.4, 1.2]
    shaft_names = ["input shaft 0\n(driven, θ = Ω0 t)", "shaft 1", "shaft 2", "output shaft 3\n→ load J_L, T_L"]
    pts = [(x, y)]
    for i, length in enumerate(lengths):
        x2 = x + length * math.cos(heading)
        y2 = y + length * math.sin(heading)
        ax.plot([x, x2], [y, y2], color="0.35", lw=5, solid_capstyle="round")
        ax.text(0.5 * (x + x2), 0.5 * (y + y2) - 0.32, shaft_names[i], ha="center", va="top",
                fontsize=8, color="0.25")
        x, y = x2, y2
        pts.append((x, y))
        if i < 3:
            # joint P: dashed extension of the incoming axis and the tilt angle
            ax.plot([x, x + 0.9 * math.cos(heading)], [y, y + 0.9 * math.sin(heading)], "k--", lw=0.8)
            new_heading = heading + math.radians(angles_deg[i])
            angle_arc(ax, (x, y), 0.75, heading, new_heading, names[i], text_r=1.45)
            ax.plot(x, y, "o", ms=9, mfc="white", mec="k")
            ax.text(x, y + 0.22, "ABC"[i], ha="center", va="bottom", fontsize=10, weight="bold")
            heading = new_heading
    # inertial axes
    arrow(ax, (-1.4, -1.4), (-0.6, -1.4), text="n1", offset=(0.05, -0.1))
    arrow(ax, (-1.4, -1.4), (-1.4, -0.6), text=plane_axis, offset=(0.05, 0.0))
    ax.text(3.6, -1.3, "positive " + slope_name + ": output axis tilted towards " + plane_axis
            + "\n(drawn: δ > 0, ξ > 0, γ < 0)", fontsize=8.5, va="center")
    ax.set_xlim(-1.6, 8.6)
    ax.set_ylim(-1.7, 1.9)
    ax.set_aspect("equal")
    ax.axis("off")


def section_axes(ax, title):
    ax.set_title(title, fontsize=10.5)
    o = (0.0, 0.0)
    arrow(ax, o, (1.5, 0.0), text="m2", offset=(0.05, -0.05))
    arrow(ax, o, (0.0, 1.5), text="m3", offset=(0.05, 0.0))
    ax.plot(0, 0, "o", ms=10, mfc="white", mec="k")
    ax.plot(0, 0, "k.", ms=4)
    ax.set_xlim(-1.6, 2.6)
    ax.set_ylim(-1.9, 1.8)
    ax.set_aspect("equal")
    ax.axis("off")
    return o


def input_section(ax):
    o = section_axes(ax, "(c) input side of joint P: section of shaft P\n"
                         "(m1 = bent shaft axis, towards the viewer)")
    a_in = math.radians(35.0)
    arrow(ax, o, (1.3 * math.cos(a_in), 1.3 * math.sin(a_in)), color="C0",
          text="input cross-arm a2", offset=(0.05, 0.02))
    angle_arc(ax, o, 0.6, 0.0, a_in, "α_in", color="C0", text_r=1.35)
    ax.text(-1.5, -1.0, "α_in = φ_in + ψ_P\nφ_in: spin angle of shaft P at P\n"
            "(θ + τ_0 at joint A)", fontsize=8.5, color="C0", va="top")


def output_section(ax):
    o = section_axes(ax, "(d) output side of joint P: section of shaft P+1\n"
                         "(m1 = bent shaft axis, towards the viewer)")
    a_out = math.radians(20.0)
    arrow(ax, o, (1.3 * math.cos(a_out), 1.3 * math.sin(a_out)), color="C2",
          text="b2 = b3 × b1", offset=(0.05, 0.0))
    b3 = a_out + math.pi / 2
    arrow(ax, o, (1.2 * math.cos(b3), 1.2 * math.sin(b3)), color="C2", lw=1.0,
          text="output cross-arm b3\n(⊥ a2, ⊥ b1)", offset=(-0.1, 0.05), ha="right")
    angle_arc(ax, o, 0.6, 0.0, a_out, "α_out", color="C2", text_r=1.45)
    ax.text(-1.5, -1.0, "α_out = φ_out + ψ_P\nb2 = a2 projected on this section plane\n"
            "pure bend β in n1–n2: tan α_out = tan α_in / cos β\n"
            "pure bend β in n1–n3: tan α_out = cos β · tan α_in",
            fontsize=8.5, color="C2", va="top")


def main():
    fig = plt.figure(figsize=(11, 11.5))
    grid = fig.add_gridspec(3, 2)
    ax1 = fig.add_subplot(grid[0, :])
    chain_view(ax1, "(a) n1–n2 plane (side view, n3 towards the viewer): θv = δ3, ξ3, γ3",
               "n2", ["δ3", "ξ3", "γ3"], [12.0, 6.0, -18.0], "θv")
    ax2 = fig.add_subplot(grid[1, :])
    chain_view(ax2, "(b) n1–n3 plane (seen from −n2, n2 into the page): θw = δ2, ξ2, γ2",
               "n3", ["δ2", "ξ2", "γ2"], [12.0, 6.0, -18.0], "θw")
    input_section(fig.add_subplot(grid[2, 0]))
    output_section(fig.add_subplot(grid[2, 1]))
    fig.text(0.5, 0.01, "Section frame = static frame · Tilt(v', w') · Spin(angle): shortest-arc "
             "tilt by the rotation vector (0, −w', v') first, spin about the bent axis second.\n"
             "Static frames: static_{P+1} = static_P · Tilt(θv_P, θw_P). The same ψ_P on both "
             "sides of joint P: an aligned joint gives φ_out = φ_in.", ha="center", fontsize=9)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    out = os.path.join(HERE, "ncv-conventions.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()
