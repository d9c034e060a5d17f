#!/usr/bin/python3
"""A Campbell diagram and a Floquet stability map with the design Python module.

1. The AH-64 Configuration I driveline (studies/drivelines/ah64_config1.toml) as an FE rotor:
   its damped natural frequencies against shaft speed, tracked by mode shape, with the 1x and
   2x running-speed lines and the critical speeds where they cross.
2. Configuration I on its three AMBs under the Table 4.5 PID controller, with U-joints: the
   largest Floquet exponent of the periodic closed loop over shaft speed x misalignment at full
   load torque (thesis Ch. 4.4; < 0 stable).

Usage (from the repository, after building the module):

    PYTHONPATH=build/libdesign/python /usr/bin/python3 \
        examples/python/campbell_and_stability_map.py --out /tmp/maps [--quick]

Writes campbell.png and stability_map.png into --out (nothing into the repository).
"""

import argparse
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import design  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
RPM = math.pi / 30  # rad/s per rev/min


def campbell(out, quick):
    driveline = design.Driveline.from_toml(
        os.path.join(REPO, "studies", "drivelines", "ah64_config1.toml"))
    speeds = np.linspace(0.0, 6000 * RPM, 31 if quick else 121)
    c = driveline.campbell(speeds, num_branches=8, orders=[1, 2], threads=2)
    fig, ax = plt.subplots(figsize=(7, 5))
    rpm = c["speeds_rad_s"] / RPM
    for k, f in enumerate(c["frequencies_rad_s"]):
        ax.plot(rpm, f / (2 * math.pi), lw=1.5, label=f"branch {k}")
    for order, style in ((1, "k--"), (2, "k:")):
        ax.plot(rpm, order * c["speeds_rad_s"] / (2 * math.pi), style, lw=1, label=f"{order}x")
    for cs in c["critical_speeds"]:
        ax.plot(cs["speed_rad_s"] / RPM, cs["frequency_rad_s"] / (2 * math.pi), "ro", ms=4)
    top = float(np.max(c["frequencies_rad_s"][:, 0])) / (2 * math.pi) * 1.2
    ax.set_ylim(0, top)
    ax.set_xlabel("shaft speed [RPM]")
    ax.set_ylabel("damped natural frequency [Hz]")
    ax.set_title("AH-64 Configuration I driveline: Campbell diagram")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    path = os.path.join(out, "campbell.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path, c


def stability_map(out, quick):
    driveline = design.NcvAmbDriveline.configuration_one(num_modes=9 if quick else 20)
    box = {
        "speeds_rad_s": list(np.linspace(200, 5000, 7 if quick else 40) * RPM),
        "torques_N_m": [2500.0],
        "misalignments_rad": list(np.radians(np.linspace(0, 8, 3 if quick else 17))),
    }
    r = driveline.robust_stability(box, refine_speeds=False, threads=2,
                                   multiplier_tolerance=1e-6)
    e = r["exponents_per_s"][0, :, 0, :]  # misalignment x speed
    fig, ax = plt.subplots(figsize=(7, 5))
    # Blue stable, red unstable, white at 0: each side on its own scale (a narrow unstable zone
    # can be 100 times larger than the stable margin).
    lo, hi = float(np.nanmin(e)), float(np.nanmax(e))
    norm = matplotlib.colors.TwoSlopeNorm(vcenter=0.0, vmin=min(lo, -1e-6), vmax=max(hi, 1e-6))
    mesh = ax.pcolormesh(np.array(r["speeds_rad_s"]) / RPM, np.degrees(r["misalignments_rad"]),
                         e, cmap="RdBu_r", norm=norm, shading="nearest")
    ticks = [norm.vmin, norm.vmin / 2, 0.0, norm.vmax / 2, norm.vmax]
    fig.colorbar(mesh, ax=ax, ticks=ticks, format="%.3g", label="max Re(Floquet exponent) [1/s]")
    ax.set_xlabel("shaft speed [RPM]")
    ax.set_ylabel("misalignment [deg]")
    ax.set_title(f"Configuration I, PID of Table 4.5, 2500 N m: S = {r['index']:.3f}")
    fig.tight_layout()
    path = os.path.join(out, "stability_map.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path, r


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="folder for the PNG files")
    parser.add_argument("--quick", action="store_true", help="coarse grids (seconds)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    path, c = campbell(args.out, args.quick)
    print(f"{path}: {len(c['critical_speeds'])} critical speeds below 6000 RPM")
    path, r = stability_map(args.out, args.quick)
    print(f"{path}: S = {r['index']:.4f}, worst exponent {r['worst_exponent_per_s']:.4g} 1/s")


if __name__ == "__main__":
    main()
