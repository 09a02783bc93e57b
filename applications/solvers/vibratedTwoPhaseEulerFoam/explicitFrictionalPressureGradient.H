/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - add grad(P_f) - P_f' grad(alpha)
    to the solids momentum equation (frictionalPressureGradient explicit)
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/
if (frictionalModelPtr.valid())
{
    const phaseModel& solid = *frictionalPhasePtr;
    const volScalarField Pf
    (
        frictionalModelPtr->frictionalPressure
        (
            solid, frictionalAlphaMinFriction, frictionalAlphaMax
        )
    );
    const volScalarField PfPrime
    (
        frictionalModelPtr->frictionalPressurePrime
        (
            solid, frictionalAlphaMinFriction, frictionalAlphaMax
        )
    );
    const volVectorField correction
    (
        fvc::grad(Pf) - PfPrime*fvc::grad(solid)
    );
    if (&solid == &phase1)
    {
        U1Eqn += correction;
    }
    else
    {
        U2Eqn += correction;
    }
}
