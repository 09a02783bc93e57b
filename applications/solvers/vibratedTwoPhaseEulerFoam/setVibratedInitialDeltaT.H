/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - first time step: only reduced,
    by the Courant limit (adjustable runs) and by T/minStepsPerPeriod
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

if (adjustTimeStep && runTime.timeIndex() == 0 && CoNum > SMALL)
{
    runTime.setDeltaT
    (
        min
        (
            maxCo*runTime.deltaTValue()/CoNum,
            min(runTime.deltaTValue(), maxDeltaT)
        )
    );
}

if (runTime.deltaTValue() > periodDeltaT*(1 + SMALL))
{
    Info<< "Initial deltaT " << runTime.deltaTValue()
        << " reduced to period/minStepsPerPeriod = " << periodDeltaT << endl;
    runTime.setDeltaT(periodDeltaT);
}
