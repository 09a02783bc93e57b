/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     centre.C
    Purpose:  Cell-centre void-fraction model.
    License:  GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "centre.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace voidFractionModels
{
    defineTypeNameAndDebug(centre, 0);
    addToRunTimeSelectionTable(voidFractionModel, centre, dictionary);
}
}


Foam::voidFractionModels::centre::centre
(
    const dictionary& dict,
    const fvMesh& mesh
)
:
    voidFractionModel(dict, mesh)
{}


Foam::scalar Foam::voidFractionModels::centre::addSolidVolume
(
    const particleSet& parts,
    const labelList& centreCell,
    scalarField& solidVolume
) const
{
    scalar mapped = 0;
    forAll(centreCell, i)
    {
        if (centreCell[i] >= 0)
        {
            const scalar V = parts.volume(i);
            solidVolume[centreCell[i]] += V;
            mapped += V;
        }
    }
    return mapped;
}


// ************************************************************************* //
