"""vibroBed: ``vibrobed design`` -- an operating point for structured bubbling from the resonance model.

For particles (d_p, rho_p, optionally a measured U_mf) and a bed (h0, width)
the recommendation is, after Guo, Boyce et al. (PNAS 2021):

    D_b      the model's one empirical input: the bubble diameter measured in
             the paper's Table 1 for the nearest particle class (the paper
             finds D_b nearly independent of particle size and density), or
             the user's --db
    u_b*     = C1 sqrt(g D_b), C1 = 0.71 (Eq. 4; Davidson & Harrison)
    h_1,c*   = C2 D_b (Eqs. 6-8)
    f        Eq. 1 with h = h0 while h0 < h_1,c*, else Eq. 2 with h_1 = h_1,c*
    A        the paper's optimum 4.5 mm (Fig. 3B), reported as Gamma = A w^2/g;
             Gamma must stay below 1 (no lift-off of the bed)
    U        U/U_mf = 1.4 (Fig. 3C), U_mf measured or Wen & Yu (1966)
    lambda_V = u_b*/f (one row per period), bubbles per row ~ width/lambda_H

Every quantity carries its basis (``model``, ``correlation``, ``experiment``,
``input``, ``definition``, ``assumption`` or ``map`` = read from a simulated
structure map written by ``vibrobed map``) and the equation or source it
comes from.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

from . import theory
from .errors import VibrobedError
from .readers import read_json

#: The paper's optimum amplitude (Fig. 3B, at 5 Hz) and gas flow (Fig. 3C).
PAPER_AMPLITUDE = 4.5e-3  # [m]
PAPER_FREQUENCY = 5.0  # [Hz] the frequency at which the amplitude was varied
PAPER_U_UMF = 1.4
#: A vibration strength above this is noted as close to lift-off.
NEAR_LIFT_OFF = 0.9
#: Beyond this distance (nearest_table1_row) the user's particles are far from every measured class.
FAR_FROM_TABLE1 = 0.7

BASES = ("model", "correlation", "experiment", "input", "definition", "assumption", "map")


@dataclass(frozen=True)
class Quantity:
    """One recommended or expected number with its unit, basis and source."""

    value: float | None
    unit: str
    basis: str
    source: str

    def __post_init__(self) -> None:
        if self.basis not in BASES:
            raise ValueError(f"unknown basis {self.basis}")


@dataclass(frozen=True)
class DesignInputs:
    d_p: float
    rho_p: float
    h0: float
    width: float
    umf: float | None = None
    rho_g: float = 1.2
    mu_g: float = 1.8e-5
    eps_s: float = theory.EPS_S_MEASURED
    d_b: float | None = None
    amplitude: float | None = None
    u_umf: float = PAPER_U_UMF
    lambda_h: float | None = None
    c1: float = theory.C1_BUBBLE_RISE
    g: float = theory.GRAVITY


@dataclass
class Design:
    inputs: DesignInputs
    quantities: dict[str, Quantity]
    notes: list[str]

    def as_dict(self) -> dict:
        return {
            "inputs": asdict(self.inputs),
            "quantities": {k: asdict(q) for k, q in self.quantities.items()},
            "notes": list(self.notes),
        }


def table1_bubble_diameter(d_p: float, rho_p: float) -> tuple[float, str]:
    """D_b [m] measured in Table 1 for the particle class nearest to (d_p, rho_p), and a line saying so."""
    row_index, _ = theory.nearest_table1_row(d_p, rho_p)
    d_b = theory.TABLE1_INPUTS_MM[row_index][0] / 1000.0
    return d_b, f"Table 1 measured D_b of the nearest particle class ({theory.PAPER_TABLE1[row_index]['particles']})"


def _check(inputs: DesignInputs) -> None:
    for name in ("d_p", "rho_p", "h0", "width", "rho_g", "mu_g", "u_umf", "g"):
        value = getattr(inputs, name)
        if not (math.isfinite(value) and value > 0):
            raise VibrobedError(f"{name} must be a positive number, got {value}")
    for name in ("umf", "d_b", "amplitude", "lambda_h"):
        value = getattr(inputs, name)
        if value is not None and not (math.isfinite(value) and value > 0):
            raise VibrobedError(f"{name} must be a positive number, got {value}")


def recommend(inputs: DesignInputs, structure_map: dict | None = None) -> Design:
    """The operating point and what to expect; ``structure_map`` is the JSON of ``vibrobed map``."""
    _check(inputs)
    q: dict[str, Quantity] = {}
    notes: list[str] = []
    eps, g = inputs.eps_s, inputs.g

    # -- the bubble diameter: the model's empirical input -------------------------------
    row_index, distance = theory.nearest_table1_row(inputs.d_p, inputs.rho_p)
    row = theory.PAPER_TABLE1[row_index]
    row_h1c_mm = theory.TABLE1_INPUTS_MM[row_index][1]
    if inputs.d_b is not None:
        d_b = inputs.d_b
        q["D_b"] = Quantity(d_b, "m", "input", "--db")
    else:
        d_b, source = table1_bubble_diameter(inputs.d_p, inputs.rho_p)
        q["D_b"] = Quantity(d_b, "m", "experiment", source)
        if distance > FAR_FROM_TABLE1:
            notes.append(f"d_p = {inputs.d_p:g} m, rho_p = {inputs.rho_p:g} kg/m3 lie far from every particle "
                         f"class of Table 1 (nearest: {row['particles']}); D_b is extrapolated: measure it and "
                         "pass --db")

    # -- the resonance model ------------------------------------------------------------
    c3 = float(theory.c3_coefficient(eps))
    c2 = float(theory.c2_coefficient(eps, inputs.c1))
    u_b = float(theory.bubble_rise_velocity(d_b, inputs.c1, g))
    h1c = float(theory.critical_height(d_b, eps, inputs.c1))
    f_bed = float(theory.resonant_frequency(inputs.h0, eps, g))
    f_layer = float(theory.resonant_frequency(h1c, eps, g))
    q["C3"] = Quantity(c3, "-", "model", f"Eq. 8 with eps_s = {eps:g}")
    q["C2"] = Quantity(c2, "-", "model", "Eq. 7")
    q["u_b_star"] = Quantity(u_b, "m/s", "model", f"Eq. 4, u_b* = C1 sqrt(g D_b), C1 = {inputs.c1:g}")
    q["h_1c_star"] = Quantity(h1c, "m", "model", "Eq. 6, h_1,c* = C2 D_b")
    q["f_r_star_h0"] = Quantity(f_bed, "Hz", "model", "Eq. 1 with h = h0")
    q["f_rc_star"] = Quantity(f_layer, "Hz", "model", "Eq. 2 with h_1 = h_1,c*")
    if inputs.h0 < h1c:
        frequency = f_bed
        q["frequency"] = Quantity(frequency, "Hz", "model",
                                  f"Eq. 1 with h = h0 (h0 = {inputs.h0:g} m below h_1,c* = {h1c:.4g} m: one row "
                                  "of bubbles in the bed at a time)")
    else:
        frequency = f_layer
        q["frequency"] = Quantity(frequency, "Hz", "model",
                                  f"Eq. 2 with h_1 = h_1,c* (h0 = {inputs.h0:g} m above h_1,c* = {h1c:.4g} m: "
                                  "the frequency no longer depends on h0)")
    if inputs.d_b is None:
        q["f_rc_star_table1"] = Quantity(float(theory.resonant_frequency(row_h1c_mm / 1000.0, eps, g)), "Hz", "model",
                                         f"Eq. 2 with the measured h_1,c = {row_h1c_mm:g} mm of that Table 1 row "
                                         f"(printed f_r,c* {row['f_rc_star']} Hz)")
    lambda_v = float(theory.vertical_spacing(u_b, frequency))
    q["lambda_V"] = Quantity(lambda_v, "m", "model", "u_b*/f (one row of bubbles per period)")

    # -- amplitude and vibration strength ----------------------------------------------
    paper_gamma = float(theory.vibration_strength(PAPER_AMPLITUDE, PAPER_FREQUENCY, g))
    if inputs.amplitude is not None:
        amplitude = inputs.amplitude
        q["amplitude"] = Quantity(amplitude, "m", "input", "--amplitude")
    else:
        amplitude = PAPER_AMPLITUDE
        gamma_at_paper = float(theory.vibration_strength(amplitude, frequency, g))
        if gamma_at_paper < 1.0:
            q["amplitude"] = Quantity(amplitude, "m", "experiment",
                                      f"the paper's optimum amplitude (Fig. 3B, varied at {PAPER_FREQUENCY:g} Hz)")
        else:
            amplitude = paper_gamma * g / (2.0 * math.pi * frequency) ** 2
            q["amplitude"] = Quantity(amplitude, "m", "assumption",
                                      f"4.5 mm would give Gamma = {gamma_at_paper:.2f} >= 1 (lift-off) at "
                                      f"{frequency:.3g} Hz: A scaled to the paper's optimum Gamma = "
                                      f"{paper_gamma:.3f} (4.5 mm at 5 Hz); the paper varied A only at 5 Hz")
    gamma = float(theory.vibration_strength(amplitude, frequency, g))
    q["Gamma"] = Quantity(gamma, "-", "definition", "Gamma = A (2 pi f)^2 / g; must stay below 1 (no lift-off)")
    if gamma >= 1.0:
        notes.append(f"Gamma = {gamma:.2f} >= 1: the bed lifts off the distributor every cycle, outside the "
                     "regime of the paper; lower the amplitude")
    elif gamma > NEAR_LIFT_OFF:
        notes.append(f"Gamma = {gamma:.2f} is close to lift-off (1); the paper's optimum was Gamma = "
                     f"{paper_gamma:.2f}: consider a smaller amplitude (--amplitude)")

    # -- gas flow -------------------------------------------------------------------------
    if inputs.umf is not None:
        umf = inputs.umf
        q["U_mf"] = Quantity(umf, "m/s", "input", "--umf (measured)")
    else:
        umf = theory.wen_yu_umf(inputs.d_p, inputs.rho_p, inputs.rho_g, inputs.mu_g, g)
        q["U_mf"] = Quantity(umf, "m/s", "correlation",
                             f"Wen & Yu (1966) with rho_g = {inputs.rho_g:g} kg/m3, mu_g = {inputs.mu_g:g} Pa s")
    u_umf_basis = ("experiment", "the paper's optimum (Fig. 3C)") if inputs.u_umf == PAPER_U_UMF else \
        ("input", "--u-umf")
    q["U_Umf"] = Quantity(inputs.u_umf, "-", *u_umf_basis)
    q["U"] = Quantity(inputs.u_umf * umf, "m/s", "definition", "U = (U/U_mf) U_mf")

    # -- what to expect --------------------------------------------------------------------
    best = best_map_point(structure_map) if structure_map is not None else None
    if inputs.lambda_h is not None:
        lambda_h = inputs.lambda_h
        q["lambda_H"] = Quantity(lambda_h, "m", "input", "--lambda-h")
    elif best is not None and best.get("lambda_H") is not None:
        lambda_h = float(best["lambda_H"])
        q["lambda_H"] = Quantity(lambda_h, "m", "map", f"measured lambda_H of the map's best run ({best['case']})")
    else:
        lambda_h = 2.0 * lambda_v / math.sqrt(3.0)
        q["lambda_H"] = Quantity(lambda_h, "m", "assumption",
                                 "2 lambda_V/sqrt(3): an equilateral triangular lattice (the paper gives no model "
                                 "for lambda_H)")
    q["bubbles_per_row"] = Quantity(inputs.width / lambda_h, "-", q["lambda_H"].basis, "width / lambda_H")
    q["rows_below_h0"] = Quantity(inputs.h0 / lambda_v, "-", "model", "h0 / lambda_V (rows in the settled bed)")
    fade = None if structure_map is None else structure_fade_height(structure_map)
    if fade is not None:
        q["structure_fade_height"] = Quantity(fade["height"], "m", "map", fade["source"])
    else:
        q["structure_fade_height"] = Quantity(
            None, "m", "experiment",
            "not predicted by the model: the paper finds structure weaker higher up in taller beds (Figs. 2D, 4B); "
            "measure it with 'vibrobed map --bands' and pass --map")

    if best is not None:
        q["frequency_map"] = Quantity(float(best["frequency"]), "Hz", "map",
                                      f"f of the highest r(2T) = {best['r_2T']:.3f} in the map ({best['case']})")
        if best.get("amplitude") is not None:
            q["amplitude_map"] = Quantity(float(best["amplitude"]), "m", "map", "A of that run")
        q["frequency_map_vs_model"] = Quantity(float(best["frequency"]) - frequency, "Hz", "map",
                                               "f(map) - f(model)")
    if inputs.h0 >= h1c and inputs.h0 < lambda_v:
        notes.append("h0 lies between h_1,c* and lambda_V: the next row forms before the previous one leaves")
    return Design(inputs, q, notes)


# --------------------------------------------------------------------------- #
# Reading a structure map (the JSON of 'vibrobed map')
# --------------------------------------------------------------------------- #

def load_structure_map(path: Path) -> dict:
    path = Path(path)
    content = read_json(path, "structure map")
    if not isinstance(content, dict) or not isinstance(content.get("points"), list):
        raise VibrobedError(f"{path} is not a structure map (no 'points' list; write one with 'vibrobed map')")
    return content


def best_map_point(structure_map: dict) -> dict | None:
    """The map point of the highest mean r(2T) (points without r(2T) are skipped)."""
    points = [p for p in structure_map.get("points", []) if p.get("r_2T") is not None and p.get("frequency")]
    return max(points, key=lambda p: p["r_2T"]) if points else None


def structure_fade_height(structure_map: dict) -> dict | None:
    """Lowest band centre where the banded structure contrast of the best-structured profile drops
    below the rows criterion (from the 'bands' part of a map), if the map has bands."""
    profiles = structure_map.get("bands") or []
    threshold = structure_map.get("criterion", {}).get("min_contrast")
    if not profiles or threshold is None:
        return None
    best = max(profiles, key=lambda p: max((b["contrast"] for b in p["bands"] if b["contrast"] is not None),
                                           default=-math.inf))
    structured = False
    for band in sorted(best["bands"], key=lambda b: b["height"]):
        if band["contrast"] is None:
            continue
        if band["contrast"] >= threshold:
            structured = True
        elif structured:
            return {"height": band["height"],
                    "source": f"lowest band above the structured ones where r(2T) - r(T) < {threshold:g} "
                              f"({best['case']})"}
    return None


# --------------------------------------------------------------------------- #
# Command line
# --------------------------------------------------------------------------- #

_ORDER = ("frequency", "amplitude", "Gamma", "U_Umf", "U_mf", "U", "D_b", "u_b_star", "lambda_V", "h_1c_star",
          "structure_fade_height", "lambda_H", "bubbles_per_row", "rows_below_h0", "f_r_star_h0", "f_rc_star",
          "f_rc_star_table1", "C2", "C3", "frequency_map", "amplitude_map", "frequency_map_vs_model")


def _format(design: Design) -> str:
    i = design.inputs
    lines = [f"vibrobed design: d_p {i.d_p:g} m, rho_p {i.rho_p:g} kg/m3, h0 {i.h0:g} m, width {i.width:g} m, "
             f"eps_s {i.eps_s:g}",
             "  recommended operating point (Guo, Boyce et al., PNAS 2021), then what to expect:"]
    keys = [k for k in _ORDER if k in design.quantities] + [k for k in design.quantities if k not in _ORDER]
    for key in keys:
        item = design.quantities[key]
        value = "n/a" if item.value is None else f"{item.value:.4g}"
        lines.append(f"  {key:22s} {value:>10s} {item.unit:4s} [{item.basis}] {item.source}")
    lines += [f"  note: {n}" for n in design.notes]
    return "\n".join(lines)


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``vibrobed design`` on the subcommand table of the main parser."""
    p = sub.add_parser("design", help="operating point for structured bubbling (resonance model)",
                       description="Recommended vibration frequency, amplitude and gas flow for a vibrated bed, "
                                   "and the bubble size, rise velocity, spacings and critical height to expect, "
                                   "after Guo, Boyce et al. (PNAS 2021). Each number states its basis: analytical "
                                   "model, correlation, experiment, input, assumption or a simulated structure map.")
    p.add_argument("--dp", type=float, required=True, help="particle diameter d_p [m]")
    p.add_argument("--rhop", type=float, required=True, help="particle density [kg/m3]")
    p.add_argument("--h0", type=float, required=True, help="settled bed height [m]")
    p.add_argument("--width", type=float, required=True, help="bed width [m]")
    p.add_argument("--umf", type=float, help="measured minimum-fluidisation velocity [m/s] (default: Wen-Yu)")
    p.add_argument("--rhog", type=float, default=1.2, help="gas density [kg/m3] (default 1.2, air)")
    p.add_argument("--mug", type=float, default=1.8e-5, help="gas viscosity [Pa s] (default 1.8e-5, air)")
    p.add_argument("--eps-s", type=float, default=theory.EPS_S_MEASURED,
                   help="bed solids fraction (default 0.63, measured in the paper)")
    p.add_argument("--db", type=float, help="bubble diameter D_b [m] (default: Table 1 row of the nearest particles)")
    p.add_argument("--amplitude", type=float, help="vibration amplitude [m] (default: the paper's 4.5 mm)")
    p.add_argument("--u-umf", type=float, default=PAPER_U_UMF, help="U/U_mf (default 1.4, the paper's optimum)")
    p.add_argument("--lambda-h", type=float, help="horizontal bubble spacing [m] (default: map, else equilateral)")
    p.add_argument("--map", type=Path, help="structure map JSON of 'vibrobed map' for comparison")
    p.add_argument("--json", help="write the design as JSON to this file ('-' = stdout only)")
    p.add_argument("--overwrite", action="store_true", help="allow replacing an existing --json file")
    p.set_defaults(handler=cmd_design)
    return p


def cmd_design(args: argparse.Namespace) -> int:
    from .report import refuse_existing_file, write_json

    inputs = DesignInputs(d_p=args.dp, rho_p=args.rhop, h0=args.h0, width=args.width, umf=args.umf,
                          rho_g=args.rhog, mu_g=args.mug, eps_s=args.eps_s, d_b=args.db, amplitude=args.amplitude,
                          u_umf=args.u_umf, lambda_h=args.lambda_h)
    structure_map = load_structure_map(args.map) if args.map is not None else None
    design = recommend(inputs, structure_map)
    content = design.as_dict()
    if args.json == "-":
        print(json.dumps(content, indent=2))
        return 0
    print(_format(design))
    if args.json:
        write_json(refuse_existing_file(Path(args.json), args.overwrite), content)
        print(f"JSON in {args.json}")
    return 0
