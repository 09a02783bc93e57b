/*---------------------------------------------------------------------------*\
    vibroBed: vibratedCfdDemFoam - pressure equation on the superficial flux
    License: GPL-3.0-or-later

        div(eps_f (eps rAU)_f grad p) = div(phiHbyA) + d(eps)/dt
\*---------------------------------------------------------------------------*/

{
    const volScalarField rAU(1.0/UEqn.A());
    const surfaceScalarField epsf(fvc::interpolate(voidfraction));
    volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
    // face flux of HbyA with the old-time part taken from the old face flux
    // (time-step-independent Rhie-Chow, the role of OpenFOAM's ddtCorr)
    const surfaceScalarField epsf0(fvc::interpolate(voidfraction.oldTime()));
    surfaceScalarField phiHbyA
    (
        "phiHbyA",
        epsf*
        (
            fvc::flux(HbyA)
          + fvc::interpolate(rAU*voidfraction.oldTime())/runTime.deltaT()
           *(phi.oldTime()/epsf0 - fvc::flux(U.oldTime()))
        )
    );
    const surfaceScalarField Dp("Dp", epsf*fvc::interpolate(voidfraction*rAU));

    while (piso.correctNonOrthogonal())
    {
        fvScalarMatrix pEqn
        (
            fvm::laplacian(Dp, p)
         ==
            fvc::div(phiHbyA) + fvc::ddt(voidfraction)
        );

        pEqn.setReference(pRefCell, pRefValue);
        pEqn.solve(mesh.solver(p.select(piso.finalInnerIter())));

        if (piso.finalNonOrthogonalIter())
        {
            phi = phiHbyA - pEqn.flux();
        }
    }

    {
        const volScalarField contErr(fvc::ddt(voidfraction) + fvc::div(phi));
        const scalar sumLocal =
            runTime.deltaTValue()
           *mag(contErr)().weightedAverage(mesh.V()).value();
        Info<< "continuity error: sum local = " << sumLocal << endl;
    }

    // cell velocity from the conservative face fluxes: at a jump of the void
    // fraction (bed surface, distributor, bubble edge) the momentum-equation
    // reconstruction HbyA - rAU eps grad(p) smears the pressure jump over
    // two cells and misses the interstitial velocity by tens of per cent;
    // the flux reconstruction keeps eps U consistent with phi, which the
    // drag needs (see docs/solvers/vibratedCfdDemFoam.md)
    if (fluxVelocity)
    {
        U = fvc::reconstruct(phi)/voidfraction;
    }
    else
    {
        U = HbyA + rAU*voidfraction*fvc::reconstruct((phi - phiHbyA)/Dp);
    }
    U.correctBoundaryConditions();
}
