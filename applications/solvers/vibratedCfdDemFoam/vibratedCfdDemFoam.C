/*---------------------------------------------------------------------------*\
    vibroBed: vibratedCfdDemFoam - unresolved CFD-DEM solver for vibrated
              gas-fluidized beds
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Application
    vibratedCfdDemFoam

Description
    A volume-averaged incompressible gas (PISO on eps, U, p) coupled
    in-process to LIGGGHTS 3.8, both in the container frame with the same
    g_eff(t) = g - a_frame(t) from constant/frameMotionProperties
    (libvibroBedFrameMotion).

    Per time step (deltaT = couplingInterval x DEM time step):
      g_eff at mid-step -> LIGGGHTS gravity; LIGGGHTS advances; particles
      gathered -> void fraction, Ksl, Us; gas PISO with the momentum
      exchange implicit in U; drag + pressure-gradient forces back to
      LIGGGHTS (the pieces of cfdDemCoupling).  The frame state of the new
      time level goes to postProcessing/frameMotion/<startTime>/
      frameMotion.dat (frameMotionLog, as vibratedTwoPhaseEulerFoam).
    Writes both sides at write times (time directory +
    restart/liggghts_<t>.restart).

Usage
    vibratedCfdDemFoam [-parallel]
    with constant/couplingProperties (see cfdDemCoupling.H),
    constant/transportProperties (nu, rho), constant/g, optionally
    constant/frameMotionProperties, and in system/controlDict optionally
    minStepsPerPeriod <N>.  See docs/solvers/vibratedCfdDemFoam.md.

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "pisoControl.H"
#include "uniformDimensionedFields.H"
#include "cfdDemCoupling.H"
#include "frameMotionModel.H"
#include "coeffRange.H"

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "CFD-DEM solver (volume-averaged gas + in-process LIGGGHTS) for "
        "vibrated gas-fluidized beds, in the container frame."
    );

    const double startWall = cfdDem::couplingTimers::wallNow();

    #include "addCheckCaseOptions.H"
    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"

    pisoControl piso(mesh);

    #include "createFields.H"

    // the CFD step is fixed by the DEM step
    const scalar dtCouple = coupling.deltaT();
    if (mag(runTime.deltaTValue() - dtCouple) > 1e-9*dtCouple)
    {
        Info<< "CFD-DEM: deltaT set to couplingInterval x DEM step = "
            << dtCouple << " s (controlDict has " << runTime.deltaTValue()
            << ")" << endl;
    }
    runTime.setDeltaT(dtCouple);

    const scalar period = frame.period();
    const label minSteps = readCheckedCoeff<label>
    (
        runTime.controlDict(), "minStepsPerPeriod", coeffRange::atLeast(0), 0
    );
    if (period > 0 && minSteps > 0 && period/dtCouple < minSteps)
    {
        FatalIOErrorInFunction(runTime.controlDict())
            << "The vibration period " << period << " s holds only "
            << period/dtCouple << " CFD steps of " << dtCouple
            << " s; minStepsPerPeriod is " << minSteps
            << exit(FatalIOError);
    }

    // forces for the first DEM interval
    coupling.sendForces(U, p);
    // start-up: mesh, fields, LIGGGHTS script, first search structures
    coupling.timers().add
    (
        "startup",
        cfdDem::couplingTimers::wallNow() - startWall,
        cfdDem::couplingTimers::cpuNow()
    );

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        const scalar tMid = runTime.value() + 0.5*runTime.deltaTValue();
        gEff = dimensionedVector
        (
            "gEff", g.dimensions(), frame.gEffective(g.value(), tMid)
        );

        ++runTime;
        Info<< "Time = " << runTime.timeName() << nl << endl;

        coupling.evolve(gEff.value());
        coupling.update(U);

        coupling.timers().start("UEqn");
        #include "UEqn.H"
        coupling.timers().stop("UEqn");
        coupling.timers().start("pEqn");
        while (piso.correct())
        {
            #include "pEqn.H"
        }
        coupling.timers().stop("pEqn");

        coupling.sendForces(U, p);

        coupling.timers().start("output");
        // frame state of the new time level (the step used g_eff(tMid))
        frameLog.write(runTime.value(), g.value());

        runTime.write();
        coupling.write();

        if (runTime.writeTime())
        {
            Info<< "CFD-DEM: particle volume " << coupling.particleVolume()
                << " m3, mapped " << coupling.mappedVolume() << " m3, "
                << "min/max void fraction " << gMin(voidfraction)
                << " / " << gMax(voidfraction) << endl;
        }

        runTime.printExecutionTime(Info);
        coupling.timers().stop("output");
    }

    // the whole run on this rank, for the share of the DEM in it
    coupling.timers().add
    (
        "total",
        cfdDem::couplingTimers::wallNow() - startWall,
        cfdDem::couplingTimers::cpuNow()
    );
    coupling.printTimings();
    Info<< "End\n" << endl;

    return 0;
}
