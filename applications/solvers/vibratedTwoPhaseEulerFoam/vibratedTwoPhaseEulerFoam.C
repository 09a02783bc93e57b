/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam
    License: GPL-3.0-or-later

Application
    vibratedTwoPhaseEulerFoam

Description
    Two-fluid (Euler-Euler) solver for a gas-fluidized bed in a vibrating
    container, solved in the container frame.  Built on OpenFOAM v1912's
    twoPhaseEulerFoam: its libraries are linked and its unchanged source
    pieces are included by path; this file adds

      - the frame motion (libvibroBedFrameMotion,
        constant/frameMotionProperties):
        g_eff(t) = g - a(t) written into the registered g every step, gh/ghf
        recomputed and p_rgh reset to p - rho gh so that p is continuous;
        x, v, a and g_eff logged to
        postProcessing/frameMotion/<t0>/frameMotion.dat
      - time-step control deltaT <= T/minStepsPerPeriod (controlDict) beside
        the Courant limit
      - PIMPLE switch solveEnergy (default yes): "no" skips the energy
        equations of both phases for isothermal scenes
      - PIMPLE switch frictionalPressureGradient implicit|explicit: explicit
        adds grad(P_f) - P_f' grad(alpha) to the solids momentum equation.

Usage
    system/controlDict:    minStepsPerPeriod 100;
    system/fvSolution:     PIMPLE { solveEnergy no; }
    constant/frameMotionProperties: see docs/models/frameMotion.md

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "twoPhaseSystem.H"
#include "PhaseCompressibleTurbulenceModel.H"
#include "pimpleControl.H"
#include "fvOptions.H"
#include "fixedValueFvsPatchFields.H"
#include "OFstream.H"
#include "frameMotionModel.H"
#include "frictionalStressModel.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Two-fluid solver for a gas-fluidized bed in a vibrating container"
        " (container frame, effective gravity g - a(t))."
    );

    #include "postProcess.H"

    #include "addCheckCaseOptions.H"
    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "createControl.H"
    #include "createFields.H"
    #include "createFieldRefs.H"
    #include "createTimeControls.H"
    #include "createFrameMotion.H"
    #include "vibratedCourantNos.H"
    #include "setVibratedInitialDeltaT.H"

    const bool faceMomentum
    (
        pimple.dict().getOrDefault("faceMomentum", false)
    );

    const bool implicitPhasePressure
    (
        mesh.solverDict(alpha1.name()).getOrDefault
        (
            "implicitPhasePressure", false
        )
    );

    #include "pUf/createDDtU.H"
    #include "createRestartableDDtU.H"      // vibroBed: DDtU kept over restarts

    // * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

    #include "createStabilityChecks.H"      // vibroBed: bounds reported
    #include "restoreRestartState.H"        // vibroBed: nothing lost on restart

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "readTimeControls.H"
        #include "vibratedCourantNos.H"
        #include "setVibratedDeltaT.H"

        ++runTime;
        Info<< "Time = " << runTime.timeName() << nl << endl;

        #include "updateFrameMotion.H"

        while (pimple.loop())
        {
            fluid.solve();
            #include "checkAlphaBounds.H"  // stop naming the cause
            fluid.correct();

            #include "contErrs.H"

            if (faceMomentum)
            {
                #include "pUf/UEqns.H"
                #include "explicitFrictionalPressureGradient.H"
                if (solveEnergy)
                {
                    #include "EEqns.H"
                }
                #include "pUf/pEqn.H"
                #include "pUf/DDtU.H"
            }
            else
            {
                #include "pU/UEqns.H"
                #include "explicitFrictionalPressureGradient.H"
                if (solveEnergy)
                {
                    #include "EEqns.H"
                }
                #include "pU/pEqn.H"
                #include "pU/DDtU.H"
            }

            if (pimple.turbCorr())
            {
                fluid.correctTurbulence();
            }
        }

        #include "write.H"

        runTime.printExecutionTime(Info);
    }

    Info<< "End\n" << endl;

    return 0;
}


// ************************************************************************* //
