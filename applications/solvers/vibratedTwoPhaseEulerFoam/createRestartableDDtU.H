/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - the phase accelerations DDtU1/DDtU2
    of the virtual-mass force, written with the fields and read back on a
    restart: the first step after a restart then uses the same
    dU/dt as the uninterrupted run instead of a zero time derivative.
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

Info<< "Creating (or reading) DDtU1 and DDtU2\n" << endl;

volVectorField DDtU1
(
    IOobject
    (
        "DDtU1",
        runTime.timeName(),
        mesh,
        IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE
    ),
    fvc::ddt(U1) + fvc::div(phi1, U1) - fvc::div(phi1)*U1
);

volVectorField DDtU2
(
    IOobject
    (
        "DDtU2",
        runTime.timeName(),
        mesh,
        IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE
    ),
    fvc::ddt(U2) + fvc::div(phi2, U2) - fvc::div(phi2)*U2
);
