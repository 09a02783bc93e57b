/*---------------------------------------------------------------------------*\
    vibroBed: solidsPressure function object - kinetic-theory and frictional
    particle pressure of a two-fluid (twoPhaseEulerFoam family) run
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "solidsPressure.H"
#include "volFields.H"
#include "phaseModel.H"
#include "kineticTheoryModel.H"
#include "radialModel.H"
#include "granularPressureModel.H"
#include "frictionalStressModel.H"
#include "turbulenceModel.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace functionObjects
{
    defineTypeNameAndDebug(solidsPressure, 0);
    addToRunTimeSelectionTable(functionObject, solidsPressure, dictionary);
}
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

const Foam::phaseModel&
Foam::functionObjects::solidsPressure::phase() const
{
    const word alphaName(IOobject::groupName("alpha", phaseName_));
    const phaseModel* ptr = mesh_.cfindObject<phaseModel>(alphaName);
    if (!ptr)
    {
        FatalErrorInFunction
            << type() << " " << name() << ": entry phase " << phaseName_
            << ": no phase field " << alphaName << " of a two-fluid solver"
            << " in the registry of " << mesh_.name()
            << exit(FatalError);
    }
    return *ptr;
}


void Foam::functionObjects::solidsPressure::selectModels()
{
    const word turbName
    (
        IOobject::groupName(turbulenceModel::propertiesName, phaseName_)
    );
    const RASModels::kineticTheoryModel* ktPtr =
        mesh_.cfindObject<RASModels::kineticTheoryModel>(turbName);
    if (!ktPtr)
    {
        FatalErrorInFunction
            << type() << " " << name() << ": entry phase " << phaseName_
            << ": constant/" << turbName << " does not select"
            << " RASModel kineticTheory (or the solver has not constructed"
            << " it); the solids pressure needs the kinetic theory"
            << exit(FatalError);
    }
    const dictionary& coeffs = ktPtr->coeffDict();

    e_ = dimensionedScalar("e", dimless, coeffs);
    alphaMax_ = dimensionedScalar("alphaMax", dimless, coeffs);
    alphaMinFriction_ = dimensionedScalar("alphaMinFriction", dimless, coeffs);

    radial_ = kineticTheoryModels::radialModel::New(coeffs);
    granular_ = kineticTheoryModels::granularPressureModel::New(coeffs);
    friction_ = kineticTheoryModels::frictionalStressModel::New(coeffs);

    Log << type() << " " << name() << ": phase " << phaseName_
        << ", e " << e_.value() << ", alphaMax " << alphaMax_.value()
        << ", alphaMinFriction " << alphaMinFriction_.value() << nl << endl;
}


void Foam::functionObjects::solidsPressure::storeField
(
    const word& fieldName,
    const volScalarField& value
)
{
    volScalarField* fieldPtr = mesh_.getObjectPtr<volScalarField>(fieldName);
    if (fieldPtr)
    {
        *fieldPtr == value;
        return;
    }
    fieldPtr = new volScalarField
    (
        IOobject
        (
            fieldName,
            time_.timeName(),
            mesh_,
            IOobject::NO_READ,
            IOobject::NO_WRITE,
            true
        ),
        value
    );
    fieldPtr->store();
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::functionObjects::solidsPressure::solidsPressure
(
    const word& name,
    const Time& runTime,
    const dictionary& dict
)
:
    fvMeshFunctionObject(name, runTime, dict),
    phaseName_("particles"),
    radial_(),
    granular_(),
    friction_(),
    e_("e", dimless, 0),
    alphaMax_("alphaMax", dimless, 0),
    alphaMinFriction_("alphaMinFriction", dimless, 0)
{
    read(dict);
}


Foam::functionObjects::solidsPressure::~solidsPressure()
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool Foam::functionObjects::solidsPressure::read(const dictionary& dict)
{
    fvMeshFunctionObject::read(dict);
    phaseName_ = dict.getOrDefault<word>("phase", "particles");
    // re-selected at the next write with the (possibly new) phase
    radial_.clear();
    granular_.clear();
    friction_.clear();
    return true;
}


bool Foam::functionObjects::solidsPressure::execute()
{
    return true;
}


bool Foam::functionObjects::solidsPressure::write()
{
    if (!friction_.valid())
    {
        selectModels();
    }

    const phaseModel& ph = phase();
    const volScalarField& alphaPhase = ph;
    const word ThetaName(IOobject::groupName("Theta", phaseName_));
    const volScalarField& Theta = mesh_.lookupObject<volScalarField>(ThetaName);

    // as kineticTheory: the phase fraction clipped at 0 for the kinetic part
    const volScalarField alpha("alpha", max(alphaPhase, scalar(0)));

    const volScalarField pKin
    (
        "pKin",
        Theta
       *granular_->granularPressureCoeff
        (
            alpha,
            radial_->g0(alpha, alphaMinFriction_, alphaMax_),
            ph.rho(),
            e_
        )
    );
    const volScalarField pFric
    (
        "pFric",
        friction_->frictionalPressure(ph, alphaMinFriction_, alphaMax_)
    );

    const wordList names
    ({
        IOobject::groupName("pKin", phaseName_),
        IOobject::groupName("pFric", phaseName_),
        IOobject::groupName("ps", phaseName_)
    });
    storeField(names[0], pKin);
    storeField(names[1], pFric);
    storeField(names[2], volScalarField("ps", pKin + pFric));

    const bool toDisk = time_.writeTime() || postProcess;
    for (const word& fieldName : names)
    {
        const volScalarField& f = mesh_.lookupObject<volScalarField>(fieldName);
        Log << "    " << fieldName << " min " << gMin(f.primitiveField())
            << " max " << gMax(f.primitiveField()) << " Pa" << nl;
        if (toDisk)
        {
            f.write();
        }
    }
    Log << endl;

    return true;
}


// ************************************************************************* //
