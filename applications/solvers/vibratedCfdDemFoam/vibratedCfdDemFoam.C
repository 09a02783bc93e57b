/*---------------------------------------------------------------------------*\
    vibroBed -- vibratedCfdDemFoam
    File:     vibratedCfdDemFoam.C
    Purpose:  Unresolved CFD-DEM solver for vibrated gas-fluidized beds: a
              volume-averaged incompressible gas (PISO on eps, U, p) coupled
              in-process to LIGGGHTS 3.8, both in the container frame with
              the same g_eff(t) = g - a_frame(t).
    License:  GPL-3.0-or-later

Description
    Per time step (deltaT = couplingInterval x DEM time step):
      g_eff at mid-step -> LIGGGHTS gravity; LIGGGHTS advances; particles
      gathered -> void fraction, Ksl, Us; gas PISO with the momentum exchange
      implicit in U; drag + pressure-gradient forces back to LIGGGHTS.
    Writes both sides at write times (time directory + restart/liggghts_<t>).
    See docs/solvers/vibratedCfdDemFoam.md.
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "pisoControl.H"
#include "uniformDimensionedFields.H"
#include "cfdDemCoupling.H"
#include "frameAcceleration.H"
#include "OFstream.H"

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "CFD-DEM solver (volume-averaged gas + in-process LIGGGHTS) for "
        "vibrated gas-fluidized beds, in the container frame."
    );

    const double startWall = couplingTimers::wallNow();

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
    const label minSteps =
        runTime.controlDict().getOrDefault<label>("minStepsPerPeriod", 0);
    if (period > 0 && minSteps > 0 && period/dtCouple < minSteps)
    {
        FatalIOErrorInFunction(runTime.controlDict())
            << "The vibration period " << period << " s holds only "
            << period/dtCouple << " CFD steps of " << dtCouple
            << " s; minStepsPerPeriod is " << minSteps
            << exit(FatalIOError);
    }

    autoPtr<OFstream> frameLog;
    if (Pstream::master())
    {
        const fileName dir =
            runTime.globalPath()/"postProcessing"/"frameMotion"
           /runTime.timeName();
        mkDir(dir);
        frameLog.reset(new OFstream(dir/"frameMotion.dat"));
        frameLog()
            << "# t displacement_x displacement_y displacement_z "
            << "acceleration_x acceleration_y acceleration_z "
            << "gEff_x gEff_y gEff_z" << nl;
    }

    // forces for the first DEM interval
    coupling.sendForces(U, p);
    // start-up: mesh, fields, LIGGGHTS script, first search structures
    coupling.timers().add
    (
        "startup",
        couplingTimers::wallNow() - startWall,
        couplingTimers::cpuNow()
    );

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        const scalar tMid = runTime.value() + 0.5*runTime.deltaTValue();
        gEff = dimensionedVector("gEff", g.dimensions(), frame.gEffective(g.value(), tMid));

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
        if (frameLog.valid())
        {
            const vector x = frame.displacement(tMid);
            const vector a = frame.acceleration(tMid);
            frameLog()
                << tMid << ' ' << x.x() << ' ' << x.y() << ' ' << x.z() << ' '
                << a.x() << ' ' << a.y() << ' ' << a.z() << ' '
                << gEff.value().x() << ' ' << gEff.value().y() << ' '
                << gEff.value().z() << nl;
        }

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
        couplingTimers::wallNow() - startWall,
        couplingTimers::cpuNow()
    );
    coupling.printTimings();
    Info<< "End\n" << endl;

    return 0;
}
