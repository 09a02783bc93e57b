/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - time step from the Courant limit
    and the vibration-period limit deltaT <= T/minStepsPerPeriod
    License: GPL-3.0-or-later

    Courant part: grow by at most 10 % of the ratio maxCo/Co and at most by
    20 % per step, shrink at once; never above maxDeltaT nor T/N.
\*---------------------------------------------------------------------------*/

if (adjustTimeStep)
{
    const scalar coRatio = maxCo/(CoNum + SMALL);
    const scalar growth = min(min(coRatio, 1.0 + 0.1*coRatio), 1.2);

    runTime.setDeltaT
    (
        min(min(growth*runTime.deltaTValue(), maxDeltaT), periodDeltaT)
    );
}
else if (runTime.deltaTValue() > periodDeltaT*(1 + SMALL))
{
    runTime.setDeltaT(periodDeltaT);
}
