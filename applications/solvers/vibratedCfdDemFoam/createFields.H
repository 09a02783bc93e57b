/*---------------------------------------------------------------------------*\
    vibroBed: vibratedCfdDemFoam - gas fields, the coupling and the frame
    motion
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

Info<< "Reading transportProperties\n" << endl;
IOdictionary transportProperties
(
    IOobject
    (
        "transportProperties",
        runTime.constant(),
        mesh,
        IOobject::MUST_READ_IF_MODIFIED,
        IOobject::NO_WRITE
    )
);
const dimensionedScalar nu("nu", dimViscosity, transportProperties);
const dimensionedScalar rhoGas("rho", dimDensity, transportProperties);
if (nu.value() <= 0 || rhoGas.value() <= 0)
{
    FatalIOErrorInFunction(transportProperties)
        << "nu = " << nu.value() << " and rho = " << rhoGas.value()
        << " must be > 0" << exit(FatalIOError);
}

Info<< "Reading field p (kinematic, p/rho)\n" << endl;
volScalarField p
(
    IOobject("p", runTime.timeName(), mesh,
        IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field U (interstitial gas velocity)\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh,
        IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

#include "readGravitationalAcceleration.H"

Info<< "Creating the CFD-DEM coupling\n" << endl;
cfdDemCoupling coupling(mesh, rhoGas.value(), (rhoGas*nu).value());
coupling.update(U);
const volScalarField& voidfraction = coupling.voidfraction();
const volScalarField& Ksl = coupling.Ksl();
const volVectorField& Us = coupling.Us();

Info<< "Reading/calculating face flux field phi (superficial)\n" << endl;
surfaceScalarField phi
(
    IOobject("phi", runTime.timeName(), mesh,
        IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    fvc::flux(voidfraction*U)
);
phi.oldTime();

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, piso.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());

// U from the face fluxes (default) or from the momentum equation
const bool fluxVelocity =
    piso.dict().getOrDefault<bool>("velocityFromFlux", true);

// container-frame motion (libvibroBedFrameMotion) and its log,
// postProcessing/frameMotion/<startTime>/frameMotion.dat
autoPtr<frameMotionModel> framePtr(frameMotionModel::New(runTime));
const frameMotionModel& frame = framePtr();
frameMotionLog frameLog(runTime, frame);

uniformDimensionedVectorField gEff
(
    IOobject("gEff", runTime.constant(), mesh,
        IOobject::NO_READ, IOobject::NO_WRITE),
    g
);
