/*---------------------------------------------------------------------------*\
    vibroBed: bedMonitor function object - pressure drop, bed height and
    solids inventory of a fluidized bed
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "bedMonitor.H"
#include "volFields.H"
#include "surfaceFields.H"
#include "uniformDimensionedFields.H"
#include "IFstream.H"
#include "OSspecific.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace functionObjects
{
    defineTypeNameAndDebug(bedMonitor, 0);
    addToRunTimeSelectionTable(functionObject, bedMonitor, dictionary);
}
}


Foam::functionObjects::bedMonitor::bedMonitor
(
    const word& name,
    const Time& runTime,
    const dictionary& dict
)
:
    fvMeshFunctionObject(name, runTime, dict),
    // The file is opened at the first write, not here: utilities that only
    // construct the function objects (decomposePar, setFields) must not
    // leave an empty bedMonitor.dat that pushes the run's data to _0.dat
    // postProcessing/<name>/<t0>/bedMonitor.dat
    writeFile(mesh_, name, typeName, false),
    bottomPatchi_(-1),
    topPatchi_(-1),
    pName_("p"),
    alphaName_(),
    rhoName_(),
    rhoValue_(-1),
    alphaIsGasFraction_(false),
    rhoInf_(1),
    alphaBed_(0.55),
    alphaThreshold_(0.275),
    direction_(0, 1, 0)
{
    read(dict);
}


bool Foam::functionObjects::bedMonitor::read(const dictionary& dict)
{
    fvMeshFunctionObject::read(dict);
    writeFile::read(dict);
    // constructed with writeToFile = false (lazy file):
    // the user's default is on
    writeToFile_ = Pstream::master() && dict.getOrDefault("writeToFile", true);

    const polyBoundaryMesh& pbm = mesh_.boundaryMesh();

    const word bottom(dict.get<word>("bottomPatch"));
    const word top(dict.get<word>("topPatch"));
    bottomPatchi_ = pbm.findPatchID(bottom);
    topPatchi_ = pbm.findPatchID(top);
    if (bottomPatchi_ < 0)
    {
        FatalIOErrorInFunction(dict)
            << "Entry bottomPatch: no patch " << bottom << exit(FatalIOError);
    }
    if (topPatchi_ < 0)
    {
        FatalIOErrorInFunction(dict)
            << "Entry topPatch: no patch " << top << exit(FatalIOError);
    }

    pName_ = dict.getOrDefault<word>("p", "p");
    alphaName_ = dict.get<word>("alpha");
    alphaIsGasFraction_ = dict.getOrDefault<bool>("alphaIsGasFraction", false);

    rhoInf_ = 1;
    if (dict.readIfPresent("rhoInf", rhoInf_) && rhoInf_ <= 0)
    {
        FatalIOErrorInFunction(dict)
            << "Entry rhoInf must be > 0, got " << rhoInf_
            << exit(FatalIOError);
    }

    rhoValue_ = -1;
    rhoName_.clear();
    if (dict.readIfPresent("rhoValue", rhoValue_))
    {
        if (rhoValue_ <= 0)
        {
            FatalIOErrorInFunction(dict)
                << "Entry rhoValue must be > 0, got " << rhoValue_
                << exit(FatalIOError);
        }
    }
    else if (alphaIsGasFraction_)
    {
        FatalIOErrorInFunction(dict)
            << "Entry rhoValue (the particle density) is required with"
            << " alphaIsGasFraction true" << exit(FatalIOError);
    }
    else
    {
        rhoName_ = dict.getOrDefault<word>
        (
            "rho",
            "thermo:rho." + IOobject::group(alphaName_)
        );
    }

    alphaBed_ = dict.get<scalar>("alphaBed");
    if (alphaBed_ <= 0 || alphaBed_ > 1)
    {
        FatalIOErrorInFunction(dict)
            << "Entry alphaBed must be in (0, 1], got " << alphaBed_
            << exit(FatalIOError);
    }
    alphaThreshold_ =
        dict.getOrDefault<scalar>("alphaThreshold", 0.5*alphaBed_);
    if (alphaThreshold_ <= 0 || alphaThreshold_ >= 1)
    {
        FatalIOErrorInFunction(dict)
            << "Entry alphaThreshold must be in (0, 1), got "
            << alphaThreshold_ << exit(FatalIOError);
    }

    if (dict.found("direction"))
    {
        const vector d(dict.get<vector>("direction"));
        if (mag(d) < VSMALL)
        {
            FatalIOErrorInFunction(dict)
                << "Entry direction has zero length" << exit(FatalIOError);
        }
        direction_ = d/mag(d);
    }
    else
    {
        // Laboratory gravity from constant/g (the solver's registered g is
        // the effective gravity, which may reverse in a vibrating frame)
        const Time& rt = mesh_.time();
        const fileName gFile(rt.globalPath()/rt.constant()/"g");
        if (!isFile(gFile))
        {
            FatalIOErrorInFunction(dict)
                << "No entry direction and no constant/g" << exit(FatalIOError);
        }
        IFstream is(gFile);
        const vector g(dictionary(is).get<vector>("value"));
        if (mag(g) < VSMALL)
        {
            FatalIOErrorInFunction(dict)
                << "No entry direction and zero constant/g"
                << exit(FatalIOError);
        }
        direction_ = -g/mag(g);
    }

    return true;
}


void Foam::functionObjects::bedMonitor::writeFileHeader(Ostream& os)
{
    writeHeader(os, "Bed monitor");
    writeHeaderValue
    (
        os, "bottomPatch", mesh_.boundaryMesh()[bottomPatchi_].name()
    );
    writeHeaderValue(os, "topPatch", mesh_.boundaryMesh()[topPatchi_].name());
    writeHeaderValue(os, "alpha", alphaName_);
    writeHeaderValue(os, "alphaIsGasFraction", Switch(alphaIsGasFraction_));
    writeHeaderValue(os, "rhoInf", rhoInf_);
    writeHeaderValue(os, "alphaBed", alphaBed_);
    writeHeaderValue(os, "alphaThreshold", alphaThreshold_);
    writeHeaderValue(os, "direction", direction_);
    writeCommented(os, "Time");
    writeTabbed(os, "p_bottom");
    writeTabbed(os, "p_top");
    writeTabbed(os, "dp");
    writeTabbed(os, "Vs");
    writeTabbed(os, "Ms");
    writeTabbed(os, "hInventory");
    writeTabbed(os, "hThreshold");
    os  << endl;
}


Foam::scalar Foam::functionObjects::bedMonitor::patchAverage
(
    const label patchi,
    const word& fieldName
) const
{
    const volScalarField& f = lookupObject<volScalarField>(fieldName);
    const scalarField& magSf = mesh_.magSf().boundaryField()[patchi];
    const scalar area = gSum(magSf);
    return rhoInf_*gSum(magSf*f.boundaryField()[patchi])/max(area, VSMALL);
}


bool Foam::functionObjects::bedMonitor::execute()
{
    return true;
}


bool Foam::functionObjects::bedMonitor::write()
{
    const volScalarField& alphaField = lookupObject<volScalarField>(alphaName_);
    const scalarField alpha
    (
        alphaIsGasFraction_
      ? scalarField(1 - alphaField.primitiveField())
      : scalarField(alphaField.primitiveField())
    );
    const scalarField& V = mesh_.V();

    const scalar pBottom = patchAverage(bottomPatchi_, pName_);
    const scalar pTop = patchAverage(topPatchi_, pName_);

    const scalar Vs = gSum(alpha*V);

    scalar Ms;
    if (rhoValue_ > 0)
    {
        Ms = rhoValue_*Vs;
    }
    else
    {
        const volScalarField& rho = lookupObject<volScalarField>(rhoName_);
        Ms = gSum(rho.primitiveField()*alpha*V);
    }

    // Bottom patch: area and mean position along the direction
    const scalarField& magSfB = mesh_.magSf().boundaryField()[bottomPatchi_];
    const vectorField& CfB = mesh_.Cf().boundaryField()[bottomPatchi_];
    const scalar areaB = gSum(magSfB);
    const scalar hBottom =
        gSum(magSfB*(CfB & direction_))/max(areaB, VSMALL);

    const scalar hInventory = Vs/(alphaBed_*max(areaB, VSMALL));

    scalar hMax = -GREAT;
    const vectorField& C = mesh_.C().primitiveField();
    forAll(alpha, celli)
    {
        if (alpha[celli] > alphaThreshold_)
        {
            hMax = max(hMax, C[celli] & direction_);
        }
    }
    reduce(hMax, maxOp<scalar>());
    const scalar hThreshold = (hMax > -GREAT) ? hMax - hBottom : 0;

    Log << type() << " " << name() << " write:" << nl
        << "    dp = " << pBottom - pTop << " Pa, Ms = " << Ms
        << " kg, hInventory = " << hInventory << " m, hThreshold = "
        << hThreshold << " m" << endl;

    if (writeToFile_)
    {
        if (!filePtr_.valid())
        {
            filePtr_ = createFile(fileName_);
            writeFileHeader(*filePtr_);
        }
        OFstream& os = *filePtr_;
        os.precision(12);
        writeCurrentTime(os);
        os  << tab << pBottom << tab << pTop << tab << pBottom - pTop
            << tab << Vs << tab << Ms << tab << hInventory
            << tab << hThreshold << endl;
    }

    return true;
}
