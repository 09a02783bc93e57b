/*---------------------------------------------------------------------------*\
    vibroBed: base class of the container-frame motion models
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "frameMotionModel.H"
#include "IFstream.H"
#include "OSspecific.H"

namespace Foam
{
    defineTypeNameAndDebug(frameMotionModel, 0);
    defineRunTimeSelectionTable(frameMotionModel, dictionary);
}


void Foam::frameMotionModel::readDirection()
{
    if (coeffs_.found("direction"))
    {
        vector d(coeffs_.get<vector>("direction"));
        if (mag(d) < VSMALL)
        {
            FatalIOErrorInFunction(coeffs_)
                << "Entry direction " << d << " has zero length"
                << exit(FatalIOError);
        }
        direction_ = d/mag(d);
        return;
    }

    // Default: opposite to gravity, read from constant/g if it exists
    // (uniformDimensionedVectorField file, parsed as a plain dictionary)
    const fileName gFile(runTime_.globalPath()/runTime_.constant()/"g");
    if (isFile(gFile))
    {
        IFstream is(gFile);
        const dictionary gDict(is);
        const vector g(gDict.get<vector>("value"));
        if (mag(g) > VSMALL)
        {
            direction_ = -g/mag(g);
            return;
        }
    }

    FatalIOErrorInFunction(coeffs_)
        << "No entry direction and no non-zero constant/g to default it to"
        << " -g/|g|" << exit(FatalIOError);
}


Foam::frameMotionModel::frameMotionModel
(
    const word& type,
    const dictionary& dict,
    const Time& runTime
)
:
    runTime_(runTime),
    coeffs_(dict.subOrEmptyDict(type + "Coeffs")),
    direction_(0, 1, 0)
{}


Foam::scalar Foam::frameMotionModel::period() const
{
    return 0;
}
