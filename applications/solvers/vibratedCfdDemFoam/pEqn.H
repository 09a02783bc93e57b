// vibroBed -- vibratedCfdDemFoam: pressure equation on the superficial flux.
// License: GPL-3.0-or-later
//   div(eps_f^2 rAU grad p) = div(phiHbyA) + d(eps)/dt

{
    const volScalarField rAU(1.0/UEqn.A());
    const surfaceScalarField epsf(fvc::interpolate(voidfraction));
    volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
    surfaceScalarField phiHbyA("phiHbyA", epsf*fvc::flux(HbyA));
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
            runTime.deltaTValue()*mag(contErr)().weightedAverage(mesh.V()).value();
        Info<< "continuity error: sum local = " << sumLocal << endl;
    }

    // cell velocity from the face pressure gradients (consistent with phi,
    // so a checkerboard pressure cannot hide from the momentum equation)
    U = HbyA + rAU*voidfraction*fvc::reconstruct((phi - phiHbyA)/Dp);
    U.correctBoundaryConditions();
}
