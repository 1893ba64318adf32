"""Dimensionless numbers of a stem in oscillatory flow after Luhar & Nepf (2016).

    EI  = E pi d^4 / 64                     flexural rigidity of a solid cylinder [N m^2]
    A   = pi d^2 / 4                        section area [m^2]
    b   = d                                 frontal width [m]
    Ca  = rho b U_w^2 l^3 / (EI)            Cauchy number
    B   = (rho - rho_s) g A l^3 / (EI)      buoyancy parameter
    A_w = U_w T / (2 pi)                    wave orbital excursion [m]
    L   = l / A_w                           length ratio
    KC  = U_w T / b                         Keulegan-Carpenter number
    Re  = U_w b / nu                        Reynolds number
"""

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .io import PostError
from .signal import up_crossings

DEFINITIONS = [
    ("EI", "E*pi*d^4/64", "N m^2"),
    ("A", "pi*d^2/4", "m^2"),
    ("b", "d", "m"),
    ("A_w", "U_w*T/(2*pi)", "m"),
    ("Ca", "rho*b*U_w^2*l^3/(EI)", "-"),
    ("B", "(rho - rho_s)*g*A*l^3/(EI)", "-"),
    ("L", "l/A_w", "-"),
    ("KC", "U_w*T/b", "-"),
    ("Re", "U_w*b/nu", "-"),
]


@dataclass
class StemProps:
    name: str
    length: float          # [m]
    diameter: float        # [m]
    youngs_modulus: float  # [Pa]
    density: float         # [kg/m^3]
    base_z: float = 0.0    # [m]


@dataclass
class CaseInfo:
    name: str
    stems: list
    gravity: float                  # |g| [m/s^2]
    fluid_density: float = None     # <buoyancy>, <hydrodynamics> or <fluid rho0>, if any
    water_depth: float = None       # the flow's depth or the fluid's h_swl, if any


def _float(el, attr, path, default=None):
    v = el.get(attr)
    if v is None:
        if default is not None:
            return default
        raise PostError(f"{path}: <{el.tag}> lacks attribute '{attr}'")
    try:
        return float(v)
    except ValueError:
        raise PostError(f"{path}: <{el.tag} {attr}=\"{v}\"> is not a number") from None


def _vector(el, attr, path):
    v = el.get(attr)
    try:
        parts = [float(x) for x in v.replace(",", " ").split()]
    except (AttributeError, ValueError):
        parts = []
    if len(parts) != 3:
        raise PostError(f"{path}: <{el.tag} {attr}=\"{v}\"> is not a 3-vector")
    return parts


def read_case(path):
    """The stems, gravity and (optional) fluid data of a kelp case file."""
    path = Path(path)
    if not path.exists():
        raise PostError(f"no such file: {path}")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise PostError(f"{path}: malformed XML ({exc})") from None
    except OSError as exc:
        raise PostError(f"cannot read {path}: {exc.strerror or exc}") from None
    if root.tag != "kelp":
        raise PostError(f"{path}: root element is <{root.tag}>, expected <kelp>")
    g = 9.81
    gel = root.find("gravity")
    if gel is not None:
        g = float(np.linalg.norm(_vector(gel, "acceleration", path)))
    stems = []
    for el in root.findall("stem"):
        base = _vector(el, "base", path) if el.get("base") else [0.0, 0.0, 0.0]
        stems.append(StemProps(el.get("name", f"stem{len(stems)}"),
                               _float(el, "length", path), _float(el, "diameter", path),
                               _float(el, "youngs_modulus", path), _float(el, "density", path),
                               base[2]))
    if not stems:
        raise PostError(f"{path}: no <stem> element")
    # The water's density: <buoyancy> or <hydrodynamics fluid_density>, or the SPH fluid's rho0.
    rho = None
    for tag, attr in (("buoyancy", "fluid_density"), ("hydrodynamics", "fluid_density"),
                      ("fluid", "rho0")):
        el = root.find(tag)
        if el is not None and el.get(attr):
            rho = _float(el, attr, path)
            break
    # The still-water depth: the prescribed flow's depth, the SPH fluid's h_swl, or the
    # wavemaker's depth (docs/FORMAT.md).
    depth = None
    for where, attr in (("hydrodynamics/waves", "depth"), ("hydrodynamics/current", "depth"),
                        ("hydrodynamics/velocity_record", "depth"), ("fluid", "h_swl"),
                        ("fluid/wavemaker", "depth")):
        el = root.find(where)
        if el is not None and el.get(attr):
            depth = _float(el, attr, path)
            break
    return CaseInfo(root.get("name", path.stem), stems, g, rho, depth)


def pick_stem(case, name=None):
    if name is None:
        return case.stems[0]
    for s in case.stems:
        if s.name == name:
            return s
    raise PostError(f"stem '{name}' not found in case '{case.name}' "
                    f"(stems: {', '.join(s.name for s in case.stems)})")


def velocity_from_gauge(t, u):
    """U_w = half the mean peak-to-peak of u over the cycles between zero up-crossings;
    also returns the mean period of those cycles [s] and the cycle count."""
    c = up_crossings(t, u)
    if c.size < 2:
        raise PostError("gauge signal has fewer than two up-crossings: cannot measure U_w")
    p2p = []
    for a, b in zip(c[:-1], c[1:]):
        sel = (t >= a) & (t <= b)
        seg = np.concatenate(([np.interp(a, t, u)], u[sel], [np.interp(b, t, u)]))
        p2p.append(seg.max() - seg.min())
    return 0.5 * float(np.mean(p2p)), float(np.mean(np.diff(c))), len(p2p)


def dimensionless(stem, velocity, period, fluid_density=1000.0, viscosity=1.0e-6,
                  gravity=9.81, length=None):
    """Ordered dict of the inputs, derived quantities and numbers (see module docstring)."""
    for name, v in (("velocity", velocity), ("period", period),
                    ("fluid density", fluid_density), ("viscosity", viscosity)):
        if not v > 0:
            raise PostError(f"{name} must be positive, got {v}")
    l = stem.length if length is None else length
    d = stem.diameter
    ei = stem.youngs_modulus * math.pi * d ** 4 / 64.0
    area = math.pi * d ** 2 / 4.0
    b = d
    a_w = velocity * period / (2.0 * math.pi)
    return {
        "inputs": [("l", l, "m"), ("d", d, "m"), ("E", stem.youngs_modulus, "Pa"),
                   ("rho_s", stem.density, "kg/m^3"), ("rho", fluid_density, "kg/m^3"),
                   ("nu", viscosity, "m^2/s"), ("g", gravity, "m/s^2"),
                   ("U_w", velocity, "m/s"), ("T", period, "s")],
        "derived": [("EI", ei, "N m^2"), ("A", area, "m^2"), ("b", b, "m"),
                    ("A_w", a_w, "m")],
        "numbers": [("Ca", fluid_density * b * velocity ** 2 * l ** 3 / ei, "-"),
                    ("B", (fluid_density - stem.density) * gravity * area * l ** 3 / ei, "-"),
                    ("L", l / a_w, "-"),
                    ("KC", velocity * period / b, "-"),
                    ("Re", velocity * b / viscosity, "-")],
    }


def submerged_length(stem, depth):
    """Length of a vertical stem below the still water level z = depth (bed at z = 0)."""
    if depth is None:
        raise PostError("--length-scale submerged needs --water-depth (or a depth attribute "
                        "in the case file)")
    l = min(stem.length, depth - stem.base_z)
    if l <= 0:
        raise PostError(f"stem base z = {stem.base_z:g} m is not below the water depth {depth:g} m")
    return l


def numbers_table(result, title=""):
    """Markdown table of definitions, inputs and values."""
    defs = {k: f for k, f, _ in DEFINITIONS}
    lines = [title, ""] if title else []
    lines += ["| quantity | definition | value | unit |", "|---|---|---|---|"]
    for group in ("inputs", "derived", "numbers"):
        for k, v, unit in result[group]:
            lines.append(f"| {k} | {defs.get(k, 'input')} | {v:.6g} | {unit} |")
    return "\n".join(lines) + "\n"
