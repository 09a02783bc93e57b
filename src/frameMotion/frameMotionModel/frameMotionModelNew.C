/*---------------------------------------------------------------------------*\
    vibroBed: selectors of the container-frame motion models
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "frameMotionModel.H"
#include "IOdictionary.H"

Foam::autoPtr<Foam::frameMotionModel> Foam::frameMotionModel::New
(
    const dictionary& dict,
    const Time& runTime
)
{
    const word modelType(dict.getOrDefault<word>("frameMotion", "none"));

    Info<< "Selecting frame motion model " << modelType << endl;

    auto cstrIter = dictionaryConstructorTablePtr_->cfind(modelType);

    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "Unknown frameMotion " << modelType << nl << nl
            << "Valid frameMotion models :" << nl
            << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }

    return cstrIter()(dict, runTime);
}


Foam::autoPtr<Foam::frameMotionModel> Foam::frameMotionModel::New
(
    const Time& runTime
)
{
    IOobject io
    (
        "frameMotionProperties",
        runTime.constant(),
        runTime,
        IOobject::MUST_READ,
        IOobject::NO_WRITE,
        false
    );

    if (!io.typeHeaderOk<IOdictionary>(true))
    {
        Info<< "No constant/frameMotionProperties: frame at rest" << endl;
        dictionary dict;
        dict.add("frameMotion", word("none"));
        return New(dict, runTime);
    }

    IOdictionary dict(io);
    return New(dict, runTime);
}
