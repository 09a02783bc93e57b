/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - set-up of the explicit frictional
    pressure gradient (PIMPLE frictionalPressureGradient explicit)
    License: GPL-3.0-or-later

    The kinetic-theory model puts the frictional pressure into the momentum
    balance only through pPrime grad(alpha) (pressure equation), i.e. with
    the strain rate frozen.  With "explicit" the remainder
        grad(P_f) - (dP_f/dalpha) grad(alpha)
    (the part of grad(P_f) due to the gradient of the shear rate,
    docs/physics.md section 3)
    is added explicitly to the solids momentum equation, so that the total
    frictional force is grad(P_f).  The frictional model is a second instance
    built from the same kineticTheoryCoeffs as the solids phase's model.
\*---------------------------------------------------------------------------*/

autoPtr<IOdictionary> frictionalTurbDictPtr;
autoPtr<kineticTheoryModels::frictionalStressModel> frictionalModelPtr;
const phaseModel* frictionalPhasePtr = nullptr;
dimensionedScalar frictionalAlphaMax("alphaMax", dimless, 1);
dimensionedScalar frictionalAlphaMinFriction("alphaMinFriction", dimless, 1);

if (frictionalPressureGradient == "explicit")
{
    for (const phaseModel* php : {&phase1, &phase2})
    {
        IOobject io
        (
            IOobject::groupName("turbulenceProperties", php->name()),
            runTime.constant(),
            mesh,
            IOobject::MUST_READ,
            IOobject::NO_WRITE,
            false
        );
        if (!io.typeHeaderOk<IOdictionary>(true))
        {
            continue;
        }
        autoPtr<IOdictionary> dictPtr(new IOdictionary(io));
        const dictionary& ras = dictPtr->subOrEmptyDict("RAS");
        if (ras.getOrDefault<word>("RASModel", word::null) == "kineticTheory")
        {
            frictionalTurbDictPtr = std::move(dictPtr);
            frictionalPhasePtr = php;
            break;
        }
    }

    if (!frictionalPhasePtr)
    {
        FatalIOErrorInFunction(pimple.dict())
            << "Entry frictionalPressureGradient explicit needs a phase with"
            << " RASModel kineticTheory" << exit(FatalIOError);
    }

    const dictionary& ktCoeffs =
        frictionalTurbDictPtr->subDict("RAS").subDict("kineticTheoryCoeffs");
    frictionalAlphaMax.read(ktCoeffs);
    frictionalAlphaMinFriction.read(ktCoeffs);
    frictionalModelPtr =
        kineticTheoryModels::frictionalStressModel::New(ktCoeffs);

    Info<< "Explicit frictional pressure gradient on phase "
        << frictionalPhasePtr->name() << endl;
}
