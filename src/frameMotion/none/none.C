/*---------------------------------------------------------------------------*\
    vibroBed: frame at rest
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "none.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace frameMotionModels
{
    defineTypeNameAndDebug(none, 0);
    addToRunTimeSelectionTable(frameMotionModel, none, dictionary);
}
}


Foam::frameMotionModels::none::none
(
    const dictionary& dict,
    const Time& runTime
)
:
    frameMotionModel(typeName, dict, runTime)
{}
