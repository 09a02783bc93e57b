"""vibroBed: where the gas goes -- the emulsion's packing and the bubbles' share of the excess gas.

The two-phase theory of fluidisation (Toomey and Johnstone 1952; Davidson and Harrison 1963)
holds that the emulsion between bubbles stays at minimum fluidisation, so that it passes
U_mf and every bit of gas above it, U - U_mf, rises as bubbles.  The size of the bubbles a bed
makes follows from that excess: in the paper's vibrated bed one row of bubbles forms per period,
so the row's volume is the excess gas of one period.  A two-fluid emulsion need not keep to
U_mf: where it expands, it lets more gas through and leaves less for the bubbles.

Per frame of solids fraction, in the analysis window after the spin-up:
- the emulsion packing: the median solids fraction of the pixels whose gas fraction is below
  EMULSION_GAS_FRACTION (the bubbles, their grey rims and the gas gap excluded);
- the bubble fraction: the share of the window's pixels whose gas fraction exceeds the
  bubble threshold (the analysis's reported one);
- the grey fraction: the share between the two, gas fraction from EMULSION_GAS_FRACTION up to
  the bubble threshold: voids too full of particles to count as bubbles, and bubble rims.

The budget (``gas_budget``) sets against U_mf the gas an emulsion at that packing passes while
drag carries its weight: Ergun's law at incipient fluidisation at the emulsion's voidage
(``theory.ergun_umf``), scaled by U_mf over Ergun's value at the packing of the bed at U_mf, so
that the drag law's offset from the measured U_mf cancels.  What is left of U, over U - U_mf, is
the share of the excess gas the bubbles can carry: 1 in the two-phase theory, 0 when the
emulsion takes it all (a bed that expands without bubbling).  Beside it, the visible bubble
flow of the frames, bubble fraction x u_b, an estimate for bubbles that span the slab.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import argparse
import json
import tomllib
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .bubbles import RunningStats
from .errors import VibrobedError
from .frames import SOLIDS_FRACTION, Frame
from .theory import ergun_umf

#: a pixel belongs to the emulsion while its gas fraction is below this
EMULSION_GAS_FRACTION = 0.5


class PhaseFractions:
    """Emulsion packing and bubble fraction of the frames after ``spin_up``, fed frame by frame."""

    def __init__(self, spin_up: float = 0.0, bubble_gas_fraction: float = 0.8) -> None:
        self.spin_up = spin_up
        self.bubble_gas_fraction = bubble_gas_fraction
        self.emulsion = RunningStats()
        self.bubbles = RunningStats()
        self.grey = RunningStats()

    def push(self, frame: Frame) -> None:
        if frame.time < self.spin_up or frame.quantity != SOLIDS_FRACTION:
            return
        solids = frame.data[np.isfinite(frame.data)]
        if solids.size == 0:
            return
        gas = 1.0 - solids
        dense = solids[gas < EMULSION_GAS_FRACTION]
        if dense.size:
            self.emulsion.add(np.median(dense))
        self.bubbles.add(np.mean(gas > self.bubble_gas_fraction))
        self.grey.add(np.mean((gas >= EMULSION_GAS_FRACTION) & (gas <= self.bubble_gas_fraction)))

    def summary(self) -> dict:
        return {"emulsion_alpha": self.emulsion.as_dict(), "bubble_fraction": self.bubbles.as_dict(),
                "grey_fraction": self.grey.as_dict(),
                "emulsion_gas_fraction_below": EMULSION_GAS_FRACTION,
                "bubble_gas_fraction_above": self.bubble_gas_fraction}


@dataclass(frozen=True)
class BedProperties:
    """What the budget needs of a case: particles, gas and flow (SI)."""

    d_p: float
    rho_p: float
    rho_g: float
    mu_g: float
    U: float
    U_mf: float
    alpha_mf: float  # solids fraction of the bed at U_mf (its packing when U_mf was measured)
    sphericity: float = 1.0


@dataclass(frozen=True)
class GasBudget:
    emulsion_alpha: float
    emulsion_flow: float  # [m/s] superficial gas flow the emulsion passes at its packing
    excess: float  # [m/s] U - U_mf
    bubble_share: float  # (U - emulsion_flow) / (U - U_mf): 1 in the two-phase theory
    bubble_fraction: float | None
    grey_fraction: float | None
    visible_bubble_flow: float | None  # [m/s] bubble_fraction x u_b
    visible_share: float | None  # visible_bubble_flow / (U - U_mf)

    def as_dict(self) -> dict:
        return asdict(self)


def emulsion_flow(alpha: float, bed: BedProperties) -> float:
    """Superficial gas flow that carries the weight of an emulsion of solids fraction ``alpha``:
    Ergun at incipient fluidisation, scaled to the measured U_mf at ``bed.alpha_mf``."""
    for name, value in (("emulsion solids fraction", alpha), ("alpha_mf", bed.alpha_mf)):
        if not 0.0 < value < 1.0:
            raise VibrobedError(f"gas budget: {name} must lie in (0, 1), got {value}")
    args = (bed.d_p, bed.rho_p, bed.rho_g, bed.mu_g)
    scale = bed.U_mf / ergun_umf(*args, voidage=1.0 - bed.alpha_mf, sphericity=bed.sphericity)
    return scale * ergun_umf(*args, voidage=1.0 - alpha, sphericity=bed.sphericity)


def gas_budget(phases: dict, bed: BedProperties, u_b: float | None = None) -> GasBudget:
    """The budget from a ``PhaseFractions.summary()`` (the analysis summary's ``phases``)."""
    alpha = (phases.get("emulsion_alpha") or {}).get("mean")
    if alpha is None:
        raise VibrobedError("gas budget: no emulsion in the frames (no pixel below the emulsion's gas fraction)")
    if bed.U <= bed.U_mf:
        raise VibrobedError(f"gas budget: U = {bed.U:g} m/s is not above U_mf = {bed.U_mf:g} m/s: no excess gas")
    flow = emulsion_flow(alpha, bed)
    excess = bed.U - bed.U_mf
    fraction = (phases.get("bubble_fraction") or {}).get("mean")
    grey = (phases.get("grey_fraction") or {}).get("mean")
    visible = fraction * u_b if (fraction is not None and u_b is not None) else None
    return GasBudget(alpha, flow, excess, (bed.U - flow) / excess, fraction, grey, visible,
                     None if visible is None else visible / excess)


def case_properties(case: Path, alpha_mf: float) -> BedProperties:
    """Particles, gas and flow of a vibrobed-case folder (params.toml and vibrobed-case.json)."""
    params_file, meta_file = case / "params.toml", case / "vibrobed-case.json"
    for f in (params_file, meta_file):
        if not f.is_file():
            raise VibrobedError(f"gas budget: {f} is missing: the case was not written by vibrobed-case")
    params = tomllib.loads(params_file.read_text())
    resolved = json.loads(meta_file.read_text()).get("resolved", {})
    try:
        return BedProperties(d_p=float(params["particles"]["d_p"]), rho_p=float(params["particles"]["rho_p"]),
                             rho_g=float(params["gas"]["rho_g"]), mu_g=float(params["gas"]["mu_g"]),
                             U=float(resolved["U"]), U_mf=float(resolved["Umf"]), alpha_mf=alpha_mf,
                             sphericity=float(params.get("flow", {}).get("sphericity", 1.0)))
    except KeyError as missing:
        raise VibrobedError(f"gas budget: {missing} is missing from {params_file} or {meta_file}") from None


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("gas-budget", help="the emulsion's packing and the bubbles' share of the excess gas",
                       description="Where the gas goes in an analysed run: the emulsion's solids fraction (from "
                                   "the analysis summary), the gas an emulsion at that packing passes (Ergun at "
                                   "incipient fluidisation, scaled to the measured U_mf), and the share of "
                                   "U - U_mf left for the bubbles (1 in the two-phase theory).")
    p.add_argument("case", type=Path, help="a vibrobed-case folder whose frames `vibrobed analyse` has analysed")
    p.add_argument("--analysis", type=Path, help="the analysis folder (default CASE/analysis)")
    p.add_argument("--alpha-mf", type=float, required=True,
                   help="solids fraction of the bed at U_mf, as measured with U_mf (vibrobed-case umf prints it)")
    p.add_argument("--json", type=Path, help="also write the budget to this file")
    p.set_defaults(handler=cmd_gas_budget)
    return p


def cmd_gas_budget(args: argparse.Namespace) -> int:
    summary_file = (args.analysis or args.case / "analysis") / "summary.json"
    if not summary_file.is_file():
        raise VibrobedError(f"gas budget: {summary_file} is missing: run `vibrobed analyse {args.case}` first")
    summary = json.loads(summary_file.read_text())
    if "phases" not in summary:
        raise VibrobedError(f"gas budget: {summary_file} has no 'phases': it was written by an older "
                            f"`vibrobed analyse`; analyse the run again")
    bed = case_properties(args.case, args.alpha_mf)
    u_b = ((summary.get("bubbles") or {}).get("u_b") or {}).get("mean")
    budget = gas_budget(summary["phases"], bed, u_b)
    mm = lambda v: "-" if v is None else f"{v * 1e3:.1f} mm/s"  # noqa: E731
    print(f"gas budget of {args.case} ({summary['phases']['emulsion_alpha']['count']} frames):")
    print(f"  U = {mm(bed.U)}, U_mf = {mm(bed.U_mf)} at alpha {bed.alpha_mf:g}: excess U - U_mf = {mm(budget.excess)}")
    print(f"  emulsion solids fraction {budget.emulsion_alpha:.4f}: it passes {mm(budget.emulsion_flow)} "
          f"({budget.emulsion_flow / bed.U_mf:.2f} U_mf)")
    print(f"  left for the bubbles: {budget.bubble_share:.2f} of the excess (two-phase theory: 1)")
    if budget.grey_fraction is not None:
        print(f"  area of the window: bubbles {budget.bubble_fraction:.4f}, grey voids and rims "
              f"{budget.grey_fraction:.4f} (gas fraction {EMULSION_GAS_FRACTION:g} up to the bubble threshold)")
    if budget.visible_bubble_flow is not None:
        print(f"  visible bubble flow: bubble fraction {budget.bubble_fraction:.4f} x u_b {u_b:.3f} m/s = "
              f"{mm(budget.visible_bubble_flow)} ({budget.visible_share:.2f} of the excess)")
    if args.json:
        args.json.write_text(json.dumps({"bed": asdict(bed), **budget.as_dict()}, indent=1))
    return 0
