/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - Courant numbers of the mixture
    flux and of the relative flux phi1 - phi2

    The relative-velocity limit counts only faces where both phases are
    present: min(alpha1, alpha2) > UrCourantMinAlpha (controlDict, default 0,
    i.e. every face as in twoPhaseEulerFoam).  In an empty freeboard the
    dispersed phase's velocity is undetermined (alpha ~ 1e-15 carries no
    momentum) and can reach tens of m/s near the walls on fine meshes, which
    would otherwise set the time step of the whole bed.
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "CourantNo.H"

{
    const scalar UrCourantMinAlpha
    (
        runTime.controlDict().getOrDefault<scalar>("UrCourantMinAlpha", 0)
    );
    if (UrCourantMinAlpha < 0 || UrCourantMinAlpha >= 0.5)
    {
        FatalIOErrorInFunction(runTime.controlDict())
            << "Entry UrCourantMinAlpha = " << UrCourantMinAlpha << " in "
            << runTime.controlDict().name() << " must lie in [0, 0.5)"
            << nl << exit(FatalIOError);
    }

    surfaceScalarField relativeFlux(mag(phi1 - phi2));
    if (UrCourantMinAlpha > 0)
    {
        relativeFlux *= pos0
        (
            min(fvc::interpolate(alpha1), fvc::interpolate(alpha2))
          - UrCourantMinAlpha
        );
    }

    const scalar UrCoNum = 0.5*gMax
    (
        fvc::surfaceSum(relativeFlux)().primitiveField()/mesh.V().field()
    )*runTime.deltaTValue();

    Info<< "Max Ur Courant Number = " << UrCoNum << endl;

    CoNum = max(CoNum, UrCoNum);
}
