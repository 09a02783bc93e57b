"""vibroBed: the parameter-file schema (types, ranges, defaults) in one place.

Every key a vibrated-bed parameter file may hold is declared here with its
type, its default (the paper's operating point, docs/physics.md) and its allowed range.  The
validator (``params.py``) and the reference page (``vibrobed-case schema``,
docs/cases/parameters.md) are both driven by this table.

License: GPL-3.0-or-later
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

#: frictional stress models the template knows: the coefficients written to
#: ``<Model>Coeffs`` inside kineticTheoryCoeffs by default (the required ones),
#: and the further optional entries a parameter file may set.
FRICTION_MODELS: dict[str, dict[str, Any]] = {
    # vibroBed models (libvibroBedFrictionalStressModels, docs/models)
    "GuoBoyce": {"phi": 28.5},
    "SrivastavaSundaresan": {"Fr": 0.05, "r": 2.0, "s": 5.0, "phi": 28.5},
    "SchaefferAlphaMax": {"phi": 28.5},
    # stock OpenFOAM v1912 models
    "JohnsonJackson": {"Fr": 0.05, "eta": 2.0, "p": 5.0, "phi": 28.5, "alphaDeltaMin": 0.05},
    "JohnsonJacksonSchaeffer": {"Fr": 0.05, "eta": 2.0, "p": 5.0, "phi": 28.5,
                                "alphaDeltaMin": 0.05},
    "Schaeffer": {"phi": 28.5},
}
FRICTION_OPTIONAL: dict[str, tuple[str, ...]] = {
    "GuoBoyce": ("delta", "transitionSlope", "schaefferCoeff", "schaefferExponent",
                 "nCompaction", "muMax", "strainRate"),
    "SrivastavaSundaresan": ("delta", "nCompaction", "muMax", "strainRate"),
    "SchaefferAlphaMax": ("coeff", "exponent", "muMax", "strainRate"),
}
#: coefficients that take a word, with their choices (all others are numbers)
FRICTION_WORD_COEFFS: dict[str, tuple[str, ...]] = {
    "strainRate": ("cellCentred", "faceAveraged"),
}
#: models that live in our library (need ``libs`` in controlDict)
VIBROBED_FRICTION_MODELS = ("GuoBoyce", "SrivastavaSundaresan", "SchaefferAlphaMax")

APPLICATIONS = ("vibratedTwoPhaseEulerFoam", "twoPhaseEulerFoam")


@dataclass(frozen=True)
class Key:
    """One parameter: its type(s), default, range and meaning."""

    type: tuple[type, ...]
    default: Any
    doc: str
    unit: str = ""
    min: float | None = None          # inclusive lower bound
    gt: float | None = None           # exclusive lower bound
    max: float | None = None          # inclusive upper bound
    lt: float | None = None           # exclusive upper bound
    choices: tuple[str, ...] | None = None
    length: int | None = None         # for lists (vectors)


@dataclass(frozen=True)
class Section:
    keys: dict[str, Key]
    doc: str
    optional: bool = False            # absent section = feature off
    free: tuple[str, ...] = field(default=())  # keys holding free tables
    absent: str = "leave it out to switch the feature off"   # what an absent optional section means


NUM = (int, float)

SCHEMA: dict[str, Section] = {
    "case": Section(doc="what the case is and which method solves it", keys={
        "title": Key((str,), "vibrated bed", "one-line description, copied into the case"),
        "solver": Key((str,), "tfm", "two-fluid model (vibratedTwoPhaseEulerFoam) or CFD-DEM "
                      "(vibratedCfdDemFoam, see [dem])",
                      choices=("tfm", "cfd-dem")),
    }),
    "particles": Section(doc="the granular phase", keys={
        "d_p": Key(NUM, 238e-6, "particle diameter", "m", gt=0, max=0.01),
        "rho_p": Key(NUM, 2500.0, "particle density", "kg/m^3", gt=0),
        "alpha_max": Key(NUM, 0.63, "maximum packing fraction (kineticTheory alphaMax)", "-",
                         gt=0, lt=1),
        "alpha_init": Key(NUM, 0.58, "solids fraction of the initial bed (below h0)", "-",
                          gt=0, lt=1),
        "epsilon_s": Key(NUM, 0.63, "bed solids fraction used by the resonance model (Eq. 1, docs/physics.md)",
                         "-", gt=0, lt=1),
        "restitution": Key(NUM, 0.9, "particle-particle restitution coefficient e", "-",
                           gt=0, max=1),
    }),
    "gas": Section(doc="the fluidizing gas (perfect gas at the reference pressure)", keys={
        "rho_g": Key(NUM, 1.2, "gas density at p_ref", "kg/m^3", gt=0),
        "mu_g": Key(NUM, 1.8e-5, "gas dynamic viscosity", "Pa s", gt=0),
        "p_ref": Key(NUM, 1e5, "pressure at the open top", "Pa", gt=0),
        "molar_mass": Key(NUM, 28.9, "molar mass (sets the isothermal gas temperature)", "kg/kmol",
                          gt=0),
    }),
    "bed": Section(doc="the container and the initial bed", keys={
        "width": Key(NUM, 0.20, "container width W (x)", "m", gt=0),
        "height": Key(NUM, 0.35, "container height (y)", "m", gt=0),
        "h0": Key(NUM, 0.10, "initial bed height", "m", gt=0),
        "thickness": Key(NUM, 0.01, "container thickness (z)", "m", gt=0),
        "geometry": Key((str,), "2D", "2D: one cell, empty front/back; 3D: thin 3D with walls",
                        choices=("2D", "3D")),
        "particle_walls": Key((str,), "noSlip",
                              "two-fluid solids at the walls: 'noSlip', 'slip' (free slip) or "
                              "'JohnsonJackson' (partial slip, bed.specularity)",
                              choices=("noSlip", "slip", "JohnsonJackson")),
        "specularity": Key(NUM, 0.01, "specularity coefficient of the Johnson-Jackson walls "
                           "(0: free slip, 1: the most tangential momentum lost)", "-", min=0, max=1),
    }),
    "flow": Section(doc="the fluidizing gas flow through the distributor", keys={
        "U_Umf": Key(NUM, 1.4, "superficial velocity over minimum fluidization velocity", "-", gt=0),
        "Umf": Key((str, int, float), "wen-yu",
                   "Umf source: 'wen-yu' or 'ergun' correlation, or a measured value in m/s"),
        "voidage_mf": Key((str, int, float), "bed",
                          "bed voidage at minimum fluidization (Ergun only)", "-",
                          gt=0, lt=1, choices=("bed",)),
        "sphericity": Key(NUM, 1.0, "particle sphericity (Ergun only)", "-", gt=0, max=1),
    }),
    "vibration": Section(doc="vertical vibration of the container, z(t) = A sin(2 pi f t + phase)",
                         keys={
        "frequency": Key(NUM, 5.0, "vibration frequency f (also the frame clock when A = 0)", "Hz",
                         gt=0),
        "amplitude": Key(NUM, 4.5e-3, "displacement amplitude A (0 = free bubbling)", "m", min=0),
        "direction": Key((list,), [0.0, 1.0, 0.0], "vibration direction (x y z)", "-", length=3),
        "phase": Key(NUM, 0.0, "phase of the displacement", "rad"),
        "start": Key(NUM, 0.0, "time at which the motion starts", "s", min=0),
        "ramp_periods": Key(NUM, 0.0, "amplitude ramps linearly over this many periods", "-", min=0),
        "table": Key((str,), None, "shaker-table signal instead of the sine: a two-column text file "
                     "'t value' (path relative to the parameter file), copied to constant/", ""),
        "table_quantity": Key((str,), None, "what the table's second column is, along direction "
                              "(default displacement [m]; acceleration [m/s^2])",
                              choices=("displacement", "acceleration")),
        "table_beyond": Key((str,), None, "motion after the last sample: clamp (default, hold the "
                            "end values), repeat (the signal is periodic) or error (refuse a run "
                            "longer than the table)", choices=("clamp", "repeat", "error")),
    }),
    "inlet_oscillation": Section(optional=True,
                                 doc="optional gas-flow oscillation at the inlet, "
                                     "U/Umf = mean + amplitude sin(2 pi frequency t + phase)",
                                 keys={
        "mean": Key(NUM, None, "mean U/Umf (replaces flow.U_Umf; default: flow.U_Umf)", "-",
                    gt=0),
        "amplitude": Key(NUM, 1.25, "amplitude in U/Umf (0 = steady inlet at the mean)", "-",
                         min=0),
        "frequency": Key(NUM, None, "oscillation frequency (default: vibration.frequency)", "Hz",
                         gt=0),
        "phase": Key(NUM, 0.0, "phase", "rad"),
    }),
    "friction": Section(doc="frictional stress model (kineticTheory, dense regime)", free=("coefficients",),
                        keys={
        "model": Key((str,), "GuoBoyce", "frictionalStressModel", choices=tuple(FRICTION_MODELS)),
        "alpha_min_friction": Key(NUM, 0.5, "solids fraction where friction starts "
                                  "(kineticTheory alphaMinFriction)", "-", gt=0, lt=1),
        "coefficients": Key((dict,), {}, "entries of <model>Coeffs (override the model defaults)"),
        "pressure_gradient": Key((str,), "implicit", "frictional-pressure gradient in "
                                 "vibratedTwoPhaseEulerFoam: 'implicit' (pPrime grad(alpha) only, "
                                 "as upstream) or 'explicit' (adds the strain-rate part of "
                                 "grad(P_f))", choices=("implicit", "explicit")),
    }),
    "mesh": Section(doc="uniform hexahedral mesh", keys={
        "cell_size": Key((str, int, float), "2 mm",
                         "cell size: a number in m, or a string '<x> mm' or '<x> d_p' (2 mm: the "
                         "coarsest on which the paper's bed bubbles at 1.4 U_mf)"),
        "min_cells": Key((int,), 4, "fewest cells allowed across the bed height h0 and the width",
                         "-", min=1),
    }),
    "time": Section(doc="run length and output, counted in vibration periods T = 1/f", keys={
        "end_periods": Key(NUM, 20.0, "end time in periods", "T", gt=0),
        "frames_per_period": Key((int,), 20, "alpha.particles frames written per period (T/N)",
                                 "-", min=1),
        "write_periods": Key(NUM, 5.0, "full field (restart) write interval in periods", "T", gt=0),
        "min_steps_per_period": Key((int,), 200, "fewest time steps per period (deltaT <= T/N)",
                                    "-", min=1),
        "max_co": Key(NUM, 0.5, "maximum Courant number", "-", gt=0),
    }),
    "analysis": Section(doc="post-processing at the end of Allrun (vibrobed analyse, docs/physics.md §5)",
                        keys={
        "spin_up_periods": Key(NUM, 5.0, "frames before this many periods are not correlated "
                               "(a run shortened by VIBROBED_END_PERIODS uses less)", "T", min=0),
        "threshold": Key(NUM, 0.8, "gas fraction of a bubble pixel", "-", gt=0, lt=1),
    }),
    "run": Section(doc="how the case runs", keys={
        "ranks": Key((int,), 2, "MPI ranks (1 = serial)", "-", min=1, max=64),
        "application": Key((str,), "vibratedTwoPhaseEulerFoam",
                           "solver; the stock twoPhaseEulerFoam ignores the vibration",
                           choices=APPLICATIONS),
        "bed_monitor": Key((bool,), True, "add the bedMonitor function object "
                           "(libvibroBedFunctionObjects)"),
        "analyse": Key((bool,), True, "Allrun ends with 'vibrobed analyse' when it is installed"),
    }),
    "dem": Section(optional=True, absent="left out, a CFD-DEM case takes these defaults; "
                   "a two-fluid case drops it",
                   doc="what only CFD-DEM needs (case.solver = 'cfd-dem': vibratedCfdDemFoam "
                       "+ LIGGGHTS)", keys={
        "coarse_graining": Key(NUM, 4.0, "parcel diameter / d_p (a parcel stands for cg^3 "
                               "particles; the drag uses d_p)", "-", min=1, max=20),
        "youngs_modulus": Key(NUM, 5e6, "Young's modulus of the (softened) contacts", "Pa", gt=0),
        "poisson": Key(NUM, 0.3, "Poisson's ratio", "-", min=0, lt=0.5),
        "restitution": Key(NUM, None, "coefficient of restitution (default: particles.restitution)",
                           "-", gt=0, max=1),
        "friction": Key(NUM, 0.5, "particle-particle friction coefficient", "-", min=0),
        "wall_friction": Key(NUM, 0.5, "particle-wall friction coefficient (front, back and "
                              "side walls; 0 lets a fluidized slab slosh)", "-", min=0),
        "rayleigh_fraction": Key(NUM, 0.2, "largest DEM time step / Rayleigh time of a parcel "
                                 "(also the solver's guard)", "-", gt=0, max=0.5),
        "coupling_interval": Key((int,), 50, "DEM steps per CFD step", "-", min=1),
        "void_fraction": Key((str,), "divided", "void-fraction model",
                             choices=("divided", "centre")),
        "smoothing_passes": Key((int,), 0, "void-fraction smoothing passes (divided)", "-", min=0),
        "drag": Key((str,), "GidaspowErgunWenYu", "drag law",
                    choices=("GidaspowErgunWenYu", "DiFelice", "Beetstra")),
        "thickness_parcels": Key(NUM, None, "slab thickness in parcel diameters (replaces "
                                 "bed.thickness; default: bed.thickness)", "-", min=1),
        "lattice_spacing": Key(NUM, 1.02, "the bed is inserted on a simple-cubic lattice of this "
                               "spacing (parcel diameters) holding the solids of alpha_init below "
                               "h0; it settles during settling_time", "-", min=1, max=2),
        "settling_time": Key(NUM, 0.1, "time for the inserted bed to settle: the vibration must "
                             "not start before it", "s", min=0),
        "dumps_per_period": Key((int,), 8, "LIGGGHTS particle VTK dumps per period (0 = none)",
                                "-", min=0),
    }),
    "output": Section(optional=True, absent="left out, the frames hold the solids (or void) "
                      "fraction only",
                      doc="extra fields in the frames, for `vibrobed mechanism`", keys={
        "solids_pressure": Key((bool,), False, "two-fluid: the solidsPressure function object "
                               "(pKin, pFric, ps of the particles) and Theta in the vtkWrite "
                               "frames; CFD-DEM: LIGGGHTS per-particle stress dumps "
                               "(post/stress/stress_*.vtp) and contact-force dumps "
                               "(post/contacts/contacts_*.vtk) at the frame interval"),
    }),
    "numerics": Section(doc="two-fluid discretisation choices (vibratedTwoPhaseEulerFoam; "
                        "the defaults are the settings on which the bed bubbles at its own "
                        "1.4 U_mf; false and 0 give the upstream formulation)", keys={
        "face_momentum": Key((bool,), True, "PIMPLE faceMomentum: momentum on faces (removes the "
                             "one-cell odd-even stripes of the cell-centred formulation)"),
        "ur_courant_min_alpha": Key(NUM, 0.01, "relative-velocity Courant limit only where both "
                                    "phases exceed this fraction, so the freeboard's spray does "
                                    "not set the time step (controlDict UrCourantMinAlpha; "
                                    "0 = every face, as upstream)", "-", min=0, lt=0.5),
    }),
    "kinetic_theory": Section(optional=True, absent="left out, the algebraic (local-equilibrium) "
                              "granular temperature", doc="granular temperature of the "
                              "particles' kinetic theory (two-fluid)", keys={
        "granular_temperature": Key((str,), "algebraic", "'algebraic': local equilibrium of "
                                    "production and dissipation (kineticTheory equilibrium on); "
                                    "'transport': its own transport equation, so agitation made "
                                    "around bubbles is carried into the emulsion (equilibrium "
                                    "off)", choices=("algebraic", "transport")),
    }),
    "perturbation": Section(doc="seeded symmetry breaking: a real bed is never uniform "
                            "(0 amplitudes give a uniform initial bed and inlet)", keys={
        "alpha_amplitude": Key(NUM, None, "initial solids fraction of each bed cell: alpha_init + "
                               "uniform noise of this amplitude (default: 0.02 two-fluid; "
                               "CFD-DEM takes 0 only)", "-", min=0, max=0.1),
        "inlet_amplitude": Key(NUM, 0.0, "inlet gas velocity of each face: U (1 + uniform noise "
                               "of this relative amplitude), mean kept (not with an oscillating inlet)",
                               "-", min=0, max=0.5),
        "seed": Key((int,), 1, "random seed (the same seed gives the same case)", "-", min=0),
    }),
    "slurm": Section(optional=True, absent="left out, a SLURM job takes these defaults; the "
                     "local runner ignores it", free=("extra",),
                     doc="batch-job settings of `--scheduler slurm` (job.slurm, sweep job "
                         "arrays); the job runs run.ranks MPI tasks", keys={
        "time": Key((str, int), "24:00:00", "time limit of one case's job (#SBATCH --time): "
                    "minutes, 'HH:MM:SS' or 'D-HH:MM:SS'"),
        "partition": Key((str,), None, "partition (#SBATCH --partition; default: the "
                         "cluster's default partition)"),
        "account": Key((str,), None, "account charged (#SBATCH --account)"),
        "nodes": Key((int,), None, "nodes of one case (#SBATCH --nodes; default: as SLURM "
                     "places run.ranks tasks)", "-", min=1),
        "ntasks_per_node": Key((int,), None, "tasks per node (#SBATCH --ntasks-per-node)",
                               "-", min=1),
        "mem_per_cpu": Key((str,), None, "memory per task, e.g. '2G' (#SBATCH --mem-per-cpu)"),
        "extra": Key((list,), [], "further #SBATCH options, e.g. [\"--qos=short\", "
                     "\"--mail-type=END\"]"),
        "environment": Key((str,), None, "shell line that sets up OpenFOAM and vibroBed in the "
                           "job (default: source the etc/bashrc of the vibroBed that wrote the "
                           "job), e.g. 'module load openfoam/v1912 && . ~/vibroBed/etc/bashrc'"),
        "table_time": Key((str, int), "00:30:00", "time limit of a sweep's tabulation job"),
    }),
}


#: defaults that depend on the solver (case.solver), for keys whose Key.default is None
SOLVER_DEFAULTS: dict[str, dict[str, Any]] = {
    # a two-fluid bed seeded +-0.02 breaks its lateral symmetry and bubbles at 1.4 U_mf; a
    # CFD-DEM bed has no initial field to seed (its parcels settle from a lattice)
    "perturbation.alpha_amplitude": {"tfm": 0.02, "cfd-dem": 0.0},
}


def fill_solver_defaults(values: dict[str, dict[str, Any]]) -> None:
    """Give keys left at None the default of the case's solver (in place)."""
    solver = values["case"]["solver"]
    for dotted, by_solver in SOLVER_DEFAULTS.items():
        section, key = dotted.split(".")
        if section in values and values[section].get(key) is None:
            values[section][key] = by_solver[solver]


def defaults() -> dict[str, dict[str, Any]]:
    """The default parameter set (optional sections left out)."""
    return {name: {k: (list(v.default) if isinstance(v.default, list) else
                       dict(v.default) if isinstance(v.default, dict) else v.default)
                   for k, v in sec.keys.items()}
            for name, sec in SCHEMA.items() if not sec.optional}


def markdown_reference() -> str:
    """The schema as a Markdown reference (docs/cases/parameters.md body)."""
    out: list[str] = []
    for name, sec in SCHEMA.items():
        opt = f" (optional section: {sec.absent})" if sec.optional else ""
        out.append(f"### `[{name}]` — {sec.doc}{opt}\n")
        out.append("| key | type | default | unit | allowed | meaning |")
        out.append("|---|---|---|---|---|---|")
        for k, key in sec.keys.items():
            names = {_tname(t) for t in key.type}
            if {"integer", "float"} <= names:
                names = (names - {"integer", "float"}) | {"number"}
            types = " or ".join(sorted(names))
            allowed = []
            if key.choices:
                allowed.append(" \\| ".join(f"`{c}`" for c in key.choices))
            if key.gt is not None:
                allowed.append(f"> {key.gt:g}")
            if key.min is not None:
                allowed.append(f"≥ {key.min:g}")
            if key.lt is not None:
                allowed.append(f"< {key.lt:g}")
            if key.max is not None:
                allowed.append(f"≤ {key.max:g}")
            if key.length:
                allowed.append(f"{key.length} numbers")
            by_solver = SOLVER_DEFAULTS.get(f"{name}.{k}")
            if by_solver is not None:
                default = ", ".join(f"`{_tomlval(v)}` ({s})" for s, v in by_solver.items())
            else:
                default = "—" if key.default is None else f"`{_tomlval(key.default)}`"
            out.append(f"| `{k}` | {types} | {default} | {key.unit} | {', '.join(allowed)} "
                       f"| {key.doc} |")
        out.append("")
    return "\n".join(out)


def _tname(t: type) -> str:
    return {int: "integer", float: "float", str: "string", bool: "boolean", list: "array",
            dict: "table"}[t]


def _tomlval(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, dict):
        return "{}" if not v else "{" + ", ".join(f"{k} = {_tomlval(x)}" for k, x in v.items()) + "}"
    if isinstance(v, list):
        return "[" + ", ".join(_tomlval(x) for x in v) + "]"
    return f"{v:g}" if isinstance(v, float) else str(v)
