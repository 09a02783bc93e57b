"""vibroBed: writer of small vibratedCfdDemFoam cases (box, gas, LIGGGHTS input).

Used by the CFD-DEM stability scenes, the CFD-DEM tests and the coupling-overhead benchmark.

License: GPL-3.0-or-later
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

HEADER = """FoamFile
{{
    version 2.0;
    format ascii;
    class {cls};
    object {obj};
}}
"""


@dataclass
class CfdDemCase:
    """Parameters of a box-shaped CFD-DEM case (y is up, gas enters at y = 0)."""

    size: tuple[float, float, float] = (8.4e-3, 27.3e-3, 8.4e-3)
    cells: tuple[int, int, int] = (4, 13, 4)
    u_in: float = 0.0                      # superficial inlet velocity [m/s]
    closed_bottom: bool = False            # wall instead of an inlet at y = 0
    d: float = 1e-3                        # parcel diameter [m]
    rho_p: float = 2500.0
    youngs: float = 5e6
    poisson: float = 0.3
    dt_dem: float = 1e-5
    coupling_interval: int = 10
    end_time: float = 0.02
    write_interval: float = 0.01
    drag: str = "GidaspowErgunWenYu"
    void_fraction: str = "centre"
    coarse_graining: float = 1.0
    floor: float = 2.1e-3                  # LIGGGHTS floor above the inlet [m]
    lattice_spacing: float = 1.05e-3       # simple-cubic bed; 0: no lattice
    bed_height: float = 8.4e-3             # lattice fills [floor, floor + bed_height]
    single: tuple[float, float, float] | None = None   # one particle at this point
    random: tuple[int, int] | None = None  # (count, seed): random centres in the box
    probes: list[tuple[float, float, float]] = field(default_factory=list)
    frame: dict | None = None              # sinusoidalCoeffs entries
    rayleigh_fraction: float = 0.2
    dump_text_every: int = 0               # LIGGGHTS text dump every n steps
    write_format: str = "ascii"
    extra_liggghts: str = ""
    neighbor_skin: float = 0.0             # 0: 0.2 d
    smoothing_passes: int = 0
    integrate: bool = True                 # False: particles stay where created
    decompose: tuple[int, int, int] = (1, 2, 1)   # simple decomposition of the gas mesh
    processors: str = ""                   # LIGGGHTS 'processors' grid, e.g. "2 1 1"; "": its own
    fv_solution: str = ""                  # system/fvSolution text; "": FV_SOLUTION (tight)
    record_forces: bool = False            # couplingProperties recordForces (forceRecord/)

    # ------------------------------------------------------------------ files
    def write(self, case: Path) -> Path:
        case = Path(case)
        for sub in ("system", "constant", "0"):
            (case / sub).mkdir(parents=True, exist_ok=True)
        files = {
            "system/blockMeshDict": self._block_mesh(),
            "system/controlDict": self._control_dict(),
            "system/fvSchemes": FV_SCHEMES,
            "system/fvSolution": self.fv_solution or FV_SOLUTION,
            "system/decomposeParDict": self._decompose(),
            "constant/transportProperties": HEADER.format(cls="dictionary", obj="transportProperties")
            + "nu [0 2 -1 0 0 0 0] 1.5e-05;\nrho [1 -3 0 0 0 0 0] 1.2;\n",
            "constant/g": HEADER.format(cls="uniformDimensionedVectorField", obj="g")
            + "dimensions [0 1 -2 0 0 0 0];\nvalue (0 -9.81 0);\n",
            "constant/couplingProperties": self._coupling(),
            "0/U": self._field_u(),
            "0/p": self._field_p(),
            "0/voidfraction": self._field_eps(),
            "in.liggghts": self._liggghts(restart=False),
            "in.liggghts.restart": self._liggghts(restart=True),
        }
        if self.frame is not None:
            coeffs = "\n".join(f"    {k} {v};" for k, v in self.frame.items())
            files["constant/frameMotionProperties"] = (
                HEADER.format(cls="dictionary", obj="frameMotionProperties")
                + f"frameMotion sinusoidal;\nsinusoidalCoeffs\n{{\n{coeffs}\n}}\n"
            )
        for name, text in files.items():
            (case / name).write_text(text)
        return case

    def _block_mesh(self) -> str:
        lx, ly, lz = self.size
        nx, ny, nz = self.cells
        bottom = "wall walls" if self.closed_bottom else "patch inlet"
        return HEADER.format(cls="dictionary", obj="blockMeshDict") + f"""
vertices ( (0 0 0) ({lx} 0 0) ({lx} {ly} 0) (0 {ly} 0)
           (0 0 {lz}) ({lx} 0 {lz}) ({lx} {ly} {lz}) (0 {ly} {lz}) );
blocks ( hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz}) simpleGrading (1 1 1) );
boundary
(
    inlet  {{ type {bottom.split()[0]}; faces ((0 4 5 1)); }}
    outlet {{ type patch; faces ((3 2 6 7)); }}
    walls  {{ type wall; faces ((0 3 7 4) (1 5 6 2) (0 1 2 3) (4 7 6 5)); }}
);
"""

    def _control_dict(self) -> str:
        probes = ""
        if self.probes:
            pts = " ".join(f"({x} {y} {z})" for x, y, z in self.probes)
            probes = f"""
functions
{{
    probes
    {{
        type probes;
        libs ("libsampling.so");
        writeControl timeStep;
        writeInterval 1;
        fields (p voidfraction U);
        probeLocations ({pts});
    }}
}}
"""
        return HEADER.format(cls="dictionary", obj="controlDict") + f"""
application vibratedCfdDemFoam;
startFrom latestTime;
startTime 0;
stopAt endTime;
endTime {self.end_time};
deltaT {self.dt_dem * self.coupling_interval};
writeControl runTime;
writeInterval {self.write_interval};
purgeWrite 0;
writeFormat {self.write_format};
writePrecision 17;
writeCompression off;
timeFormat general;
timePrecision 8;
runTimeModifiable false;
{probes}
"""

    def _decompose(self) -> str:
        nx, ny, nz = self.decompose
        return HEADER.format(cls="dictionary", obj="decomposeParDict") + f"""
numberOfSubdomains {nx * ny * nz};
method simple;
coeffs {{ n ({nx} {ny} {nz}); }}
"""

    def _coupling(self) -> str:
        return HEADER.format(cls="dictionary", obj="couplingProperties") + f"""
liggghtsInput           "in.liggghts";
liggghtsRestartInput    "in.liggghts.restart";
couplingInterval        {self.coupling_interval};
voidFractionModel       {self.void_fraction};
dividedCoeffs {{ subPointRadius 0.75; smoothingPasses {self.smoothing_passes}; }}
dragModel               {self.drag};
pressureGradientForce   on;
coarseGrainingFactor    {self.coarse_graining};
minVoidFraction         0.2;
rayleighFraction        {self.rayleigh_fraction};
particleDumpInterval    0;
recordForces            {"on" if self.record_forces else "off"};
"""

    def _field_u(self) -> str:
        inlet = (
            "inlet { type noSlip; }"
            if self.closed_bottom
            else f"inlet {{ type fixedValue; value uniform (0 {self.u_in} 0); }}"
        )
        return HEADER.format(cls="volVectorField", obj="U") + f"""
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 {self.u_in} 0);
boundaryField
{{
    {inlet}
    outlet {{ type pressureInletOutletVelocity; value uniform (0 0 0); }}
    walls {{ type slip; }}
}}
"""

    def _field_p(self) -> str:
        return HEADER.format(cls="volScalarField", obj="p") + """
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    inlet { type zeroGradient; }
    outlet { type fixedValue; value uniform 0; }
    walls { type zeroGradient; }
}
"""

    def _field_eps(self) -> str:
        inlet = "zeroGradient" if self.closed_bottom else "fixedValue; value uniform 1"
        return HEADER.format(cls="volScalarField", obj="voidfraction") + f"""
dimensions [0 0 0 0 0 0 0];
internalField uniform 1;
boundaryField
{{
    inlet {{ type {inlet}; }}
    outlet {{ type zeroGradient; }}
    walls {{ type zeroGradient; }}
}}
"""

    def _liggghts(self, restart: bool) -> str:
        lx, ly, lz = self.size
        walls = "\n".join(
            f"fix w{i} all wall/gran model hertz tangential history primitive type 2 {p} {v}"
            for i, (p, v) in enumerate(
                [("xplane", 0.0), ("xplane", lx), ("yplane", self.floor),
                 ("yplane", ly), ("zplane", 0.0), ("zplane", lz)]
            )
        )
        # type 1: particles, type 2: frictionless walls
        materials = f"""fix m1 all property/global youngsModulus peratomtype {self.youngs} {self.youngs}
fix m2 all property/global poissonsRatio peratomtype {self.poisson} {self.poisson}
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.9 0.9 0.9 0.9
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.0 0.0 0.0
"""
        grid = f"processors {self.processors}\n" if self.processors else ""
        if restart:
            setup = grid + "atom_modify map array\nread_restart ${vibroBed_restartFile}\nnewton off\ncommunicate single vel yes\n"
            creation = ""
        else:
            setup = f"""atom_style granular
{grid}atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block 0 {lx} {self.floor} {ly} 0 {lz} units box
create_box 2 domain
"""
            creation = ""
            if self.single is not None:
                x, y, z = self.single
                creation = f"create_atoms 1 single {x} {y} {z} units box\n"
            elif self.random is not None:
                n, seed = self.random
                rng = np.random.default_rng(seed)
                pts = rng.uniform((0, self.floor, 0), (lx, ly, lz), size=(n, 3))
                creation = "".join(
                    f"create_atoms 1 single {x:.9g} {y:.9g} {z:.9g} units box\n"
                    for x, y, z in pts
                )
            elif self.lattice_spacing > 0:
                a = self.lattice_spacing
                top = self.floor + self.bed_height
                creation = (
                    f"lattice sc {a} origin 0.5 0.5 0.5\n"
                    f"region bed block 0 {lx} {self.floor} {top} 0 {lz} units box\n"
                    "create_atoms 1 region bed units box\n"
                )
                # shift the lattice up onto the floor region
                creation = creation.replace(
                    "origin 0.5 0.5 0.5",
                    f"origin 0.5 {0.5 + (self.floor / a) % 1.0:.12f} 0.5",
                )
            creation += f"set group all diameter {self.d} density {self.rho_p}\n"
        dump = ""
        if self.dump_text_every > 0:
            dump = (
                f"dump dtxt all custom {self.dump_text_every} ${{vibroBed_case}}/particles_*.txt "
                "id x y z vx vy vz radius\ndump_modify dtxt sort id\n"
            )
        return f"""# vibroBed test case (generated)
{setup}neighbor {self.neighbor_skin or 0.2 * self.d} bin
neigh_modify delay 0
{materials}pair_style gran model hertz tangential history
pair_coeff * *
timestep {self.dt_dem}
{walls}
{creation}{"fix integr all nve/sphere" if self.integrate else "# fixed bed: no integrator"}
fix cfd all couple/cfd couple_every {self.coupling_interval} mpi
fix cfd2 all couple/cfd/force
thermo_style custom step atoms ke
thermo 10000
thermo_modify lost ignore norm no
{dump}{self.extra_liggghts}
"""


def liggghts_replay_script(case: Path, output_dir: Path, read_only: bool = False) -> str:
    """A plain LIGGGHTS input that replays the DEM side of a finished coupled run of `case`
    (run with recordForces on): its own script, then per coupling interval the recorded
    fluid forces (fix addforce from atomfile variables) and gravity (fix gravity from
    file variables), in the same 'run N pre no post no' chunks.  Fix order as in the
    coupled run (script, fluid force, gravity), so each particle's force is summed in the
    same order.  Files the script writes go to output_dir.  read_only: the same script
    without the runs (what reading the record costs)."""
    case = Path(case)
    record = case / "forceRecord"
    info = dict(line.split() for line in (record / "info").read_text().splitlines())
    interval = int(info["couplingInterval"])
    n_intervals = len((record / "gm.txt").read_text().split())
    if n_intervals == 0:
        raise ValueError(f"{record}: no coupling interval recorded")
    var = "".join(f"variable vibroBed_r{c} atomfile {record / (c + '.atom')}\n"
                  for c in ("fx", "fy", "fz"))
    var += "".join(f"variable vibroBed_rg{c} file {record / ('g' + c + '.txt')}\n"
                   f"variable vibroBed_g{c} equal v_vibroBed_rg{c}\n" for c in "xyzm")
    return (
        f"variable vibroBed_case string {output_dir}\n"
        + (case / "in.liggghts").read_text()
        + "\n# vibroBed replay of the coupled run's forces\n" + var
        + "fix vibroBedReplay all addforce v_vibroBed_rfx v_vibroBed_rfy v_vibroBed_rfz\n"
        "fix vibroBedGravity all gravity v_vibroBed_gm vector v_vibroBed_gx v_vibroBed_gy "
        "v_vibroBed_gz\n"
        f"variable vibroBed_k loop {n_intervals}\n"
        "label vibroBed_interval\n"
        + ("" if read_only else f"run {interval} pre no post no\n") +
        # 'next' takes variables of one style at a time
        "next vibroBed_rfx vibroBed_rfy vibroBed_rfz\n"
        "next vibroBed_rgx vibroBed_rgy vibroBed_rgz vibroBed_rgm\n"
        "next vibroBed_k\n"
        "jump SELF vibroBed_interval\n"
    )


FV_SCHEMES = HEADER.format(cls="dictionary", obj="fvSchemes") + """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    default none;
    div(phi,U) Gauss upwind;
    div((epsNu*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
"""

FV_SOLUTION = HEADER.format(cls="dictionary", obj="fvSolution") + """
solvers
{
    p { solver PCG; preconditioner DIC; tolerance 1e-10; relTol 0; }
    pFinal { $p; }
    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-10; relTol 0; }
}
PISO
{
    nCorrectors 2;
    nNonOrthogonalCorrectors 0;
    momentumPredictor yes;
    pRefCell 0;
    pRefValue 0;
}
"""

