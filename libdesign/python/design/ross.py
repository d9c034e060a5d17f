"""Rotors saved by ROSS (the open-source Python rotordynamics code), read as design drivelines.

ROSS saves a rotor (``Rotor.save``) as one TOML file: ``ross_version``, a ``[parameters]``
table, and one table per element named ``"<Class>_<tag>"`` holding the arguments of that
element's constructor:

* ``ShaftElement``: ``L``, ``idl``, ``odl``, ``idr``, ``odr`` (inner/outer diameters at the left
  and right ends), ``n`` (the element joins nodes n and n+1), ``material`` (a sub-table with
  ``name``, ``rho``, ``E``, ``G_s``), ``axial_force``, ``torque``, ``shear_effects``,
  ``rotary_inertia``, ``gyroscopic``;
* ``DiskElement``: ``n``, ``m``, ``Id`` (diametral), ``Ip`` (polar);
* ``BearingElement`` / ``SealElement``: ``n``, ``kxx``, ``kyy``, ``kxy``, ``kyx``, ``cxx``, ...
  (each a number or a list over ``frequency`` [rad/s]), ``n_link``;
* ``PointMass``: ``n``, ``m`` (or ``mx``, ``my``).

ROSS's lateral axes are x and y with the shaft along z; here the shaft is along x and the
lateral axes are y and z, so ROSS (x, y, z) maps to (y, z, x) (a rotation: handedness and the
spin direction are kept) and k_xx -> stiffness_yy, k_yy -> stiffness_zz, k_xy -> stiffness_yz.

Each shaft element becomes a segment of one element (the mesh stays ROSS's), consecutive
segments joined rigidly. What the reader cannot carry is refused or stated:
tapered elements are taken with the mean of their end diameters (a warning); frequency-dependent
bearing coefficients are interpolated at ``speed_rad_s``; bearings linked to another node
(``n_link``) and other element classes are refused.
"""

import math
import tomllib
import warnings

__all__ = ["read_ross", "load_ross"]

_BEARING_CLASSES = ("BearingElement", "SealElement")


class RossFormatError(ValueError):
    """A ROSS file this reader cannot translate (the message names the element and the key)."""


def _coefficient(element, tag, key, speed_rad_s, default=0.0):
    value = element.get(key, default)
    if value is None:
        return None
    if isinstance(value, (int, float)):
        return float(value)
    values = [float(v) for v in value]
    if len(values) == 1:
        return values[0]
    freq = element.get("frequency")
    if freq is None or len(freq) != len(values):
        raise RossFormatError(
            f"{tag}.{key}: {len(values)} values need a 'frequency' list of the same length")
    freq = [float(f) for f in freq]
    if speed_rad_s <= freq[0]:
        if speed_rad_s < freq[0]:
            warnings.warn(f"{tag}.{key}: speed {speed_rad_s} rad/s below the table "
                          f"({freq[0]} rad/s): the first value is used")
        return values[0]
    if speed_rad_s >= freq[-1]:
        if speed_rad_s > freq[-1]:
            warnings.warn(f"{tag}.{key}: speed {speed_rad_s} rad/s above the table "
                          f"({freq[-1]} rad/s): the last value is used")
        return values[-1]
    for i in range(1, len(freq)):
        if speed_rad_s <= freq[i]:
            w = (speed_rad_s - freq[i - 1]) / (freq[i] - freq[i - 1])
            return values[i - 1] + w * (values[i] - values[i - 1])
    return values[-1]


def read_ross(path, speed_rad_s=0.0, hold_axial_torsion=True, elements_per_shaft_element=1,
              stiffness_damping_s=0.0):
    """Reads a ROSS rotor file and returns ``{"driveline": {...}}``, the [driveline] table that
    design.Driveline.from_dict builds (SI units, keys as in study files).

    speed_rad_s: where frequency-dependent bearing coefficients are taken.
    hold_axial_torsion: fix the axial and torsional DOFs of the first node (ROSS bearings carry
    no axial or torsional stiffness, so these would be rigid-body modes at zero frequency).
    elements_per_shaft_element: finite elements per ROSS shaft element (1 keeps ROSS's mesh).
    stiffness_damping_s: material damping xi of C = xi K given to every material [s]. ROSS
    materials carry none; an undamped FE shaft under AMB feedback can be destabilised in its
    highest element modes by the loop's phase lag (spillover), which a small xi (1e-6 s: a
    damping ratio of 3e-4 at 100 Hz) removes.
    """
    with open(path, "rb") as f:
        data = tomllib.load(f)
    shafts, disks, bearings, masses = [], [], [], []
    for key, element in data.items():
        if key in ("ross_version", "parameters") or key.startswith("_"):
            continue
        if not isinstance(element, dict):
            raise RossFormatError(f"{path}: top-level key {key!r} is not an element table")
        cls = key.split("_", 1)[0]
        element = dict(element)
        element["_tag"] = key
        if cls == "ShaftElement":
            shafts.append(element)
        elif cls == "DiskElement":
            disks.append(element)
        elif cls in _BEARING_CLASSES:
            bearings.append(element)
        elif cls == "PointMass":
            masses.append(element)
        else:
            raise RossFormatError(
                f"{path}: element {key!r} of class {cls!r} is not supported (supported: "
                f"ShaftElement, DiskElement, BearingElement, SealElement, PointMass)")
    if not shafts:
        raise RossFormatError(f"{path}: no ShaftElement tables")
    shafts.sort(key=lambda e: int(e["n"]))
    for i, e in enumerate(shafts):
        if int(e["n"]) != shafts[0]["n"] + i:
            raise RossFormatError(
                f"{path}: shaft elements must form one line of consecutive nodes; "
                f"{e['_tag']} has n = {e['n']}")
    first_node = int(shafts[0]["n"])

    materials, segments, couplings = {}, [], []
    node_x = [0.0]
    shear = {bool(e.get("shear_effects", True)) for e in shafts}
    rotary = {bool(e.get("rotary_inertia", True)) for e in shafts}
    if len(shear) > 1 or len(rotary) > 1:
        warnings.warn(f"{path}: shaft elements mix beam theories; Timoshenko is used for all")
        theory = "timoshenko"
    elif shear.pop():
        theory = "timoshenko"
    else:
        theory = "rayleigh" if rotary.pop() else "euler_bernoulli"
    if not all(bool(e.get("gyroscopic", True)) for e in shafts):
        warnings.warn(f"{path}: gyroscopic = false is ignored (the model is always gyroscopic)")

    for e in shafts:
        tag = e["_tag"]
        mat = e.get("material")
        if not isinstance(mat, dict):
            raise RossFormatError(f"{tag}.material: expected a table with name, rho, E, G_s")
        name = str(mat.get("name", f"material of {tag}"))
        entry = {
            "name": name,
            "density_kg_m3": float(mat["rho"]),
            "youngs_modulus_GPa": float(mat["E"]) / 1e9,
            "shear_modulus_GPa": float(mat["G_s"]) / 1e9,
            "stiffness_damping_s": float(stiffness_damping_s),
        }
        if name in materials and materials[name] != entry:
            raise RossFormatError(f"{tag}.material: two materials named {name!r} differ")
        materials[name] = entry
        length = float(e["L"])
        od = 0.5 * (float(e["odl"]) + float(e["odr"]))
        inner = 0.5 * (float(e.get("idl", 0.0)) + float(e.get("idr", 0.0)))
        if e["odl"] != e["odr"] or e.get("idl", 0.0) != e.get("idr", 0.0):
            warnings.warn(f"{tag}: tapered element taken with its mean diameters "
                          f"(outer {od} m, inner {inner} m)")
        segment = {
            "name": str(e.get("tag", tag)),
            "start_m": node_x[-1],
            "length_m": length,
            "outer_diameter_m": od,
            "material": name,
            "elements": int(elements_per_shaft_element),
        }
        if inner > 0.0:
            segment["wall_mm"] = 0.5 * (od - inner) * 1e3
        if float(e.get("axial_force", 0.0)) != 0.0:
            segment["axial_force_N"] = float(e["axial_force"])
        if float(e.get("torque", 0.0)) != 0.0:
            segment["torque_Nm"] = float(e["torque"])
        if segments:
            couplings.append({"from": segments[-1]["name"], "to": segment["name"], "type": "rigid"})
        segments.append(segment)
        node_x.append(node_x[-1] + length)

    def station(n, tag):
        i = int(n) - first_node
        if i < 0 or i > len(segments):
            raise RossFormatError(f"{tag}.n: node {n} is not on the shaft (nodes {first_node}.."
                                  f"{first_node + len(segments)})")
        seg = segments[min(i, len(segments) - 1)]
        return {"segment": seg["name"], "x_m": node_x[i]}

    out_disks = []
    for e in disks:
        d = station(e["n"], e["_tag"])
        d.update({"mass_kg": float(e["m"]), "polar_inertia_kg_m2": float(e.get("Ip", 0.0)),
                  "transverse_inertia_kg_m2": float(e.get("Id", 0.0))})
        out_disks.append(d)
    for e in masses:
        mx = float(e.get("mx") or e.get("m") or 0.0)
        my = float(e.get("my") or e.get("m") or 0.0)
        if not math.isclose(mx, my):
            raise RossFormatError(f"{e['_tag']}: mx != my is not supported (isotropic masses only)")
        d = station(e["n"], e["_tag"])
        d.update({"mass_kg": mx})
        out_disks.append(d)

    out_bearings = []
    for e in bearings:
        tag = e["_tag"]
        if e.get("n_link") is not None:
            raise RossFormatError(f"{tag}.n_link: bearings linked to another node (a support "
                                  "structure) are not supported; only bearings to ground")
        b = station(e["n"], tag)
        kxx = _coefficient(e, tag, "kxx", speed_rad_s)
        kyy = _coefficient(e, tag, "kyy", speed_rad_s, None)
        cxx = _coefficient(e, tag, "cxx", speed_rad_s)
        cyy = _coefficient(e, tag, "cyy", speed_rad_s, None)
        b.update({
            "stiffness_yy_N_m": kxx,
            "stiffness_zz_N_m": kxx if kyy is None else kyy,
            "stiffness_yz_N_m": _coefficient(e, tag, "kxy", speed_rad_s),
            "stiffness_zy_N_m": _coefficient(e, tag, "kyx", speed_rad_s),
            "damping_yy_N_s_m": cxx,
            "damping_zz_N_s_m": cxx if cyy is None else cyy,
            "damping_yz_N_s_m": _coefficient(e, tag, "cxy", speed_rad_s),
            "damping_zy_N_s_m": _coefficient(e, tag, "cyx", speed_rad_s),
        })
        kzz = _coefficient(e, tag, "kzz", speed_rad_s)
        if kzz:
            b["axial_stiffness_N_m"] = kzz
        for key in ("mxx", "myy", "mxy", "myx"):
            if _coefficient(e, tag, key, speed_rad_s):
                warnings.warn(f"{tag}.{key}: bearing mass coefficients are ignored")
        out_bearings.append(b)

    driveline = {
        "element": theory,
        "materials": list(materials.values()),
        "segments": segments,
    }
    if couplings:
        driveline["couplings"] = couplings
    if out_disks:
        driveline["disks"] = out_disks
    if out_bearings:
        driveline["bearings"] = out_bearings
    if hold_axial_torsion:
        driveline["constraints"] = [
            {"segment": segments[0]["name"], "x_m": 0.0, "dofs": ["axial", "torsion"]}]
    return {"driveline": driveline}


def load_ross(path, **kwargs):
    """read_ross, then design.Driveline.from_dict: the rotor as a design driveline."""
    from . import Driveline

    return Driveline.from_dict(read_ross(path, **kwargs))
