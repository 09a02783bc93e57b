/*---------------------------------------------------------------------------*\
    vibroBed: cell-centre void-fraction model of the CFD-DEM coupling
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "centre.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace cfdDem
{
namespace voidFractionModels
{
    defineTypeNameAndDebug(centre, 0);
    addToRunTimeSelectionTable(voidFractionModel, centre, dictionary);
}
}
}


Foam::cfdDem::voidFractionModels::centre::centre
(
    const dictionary& dict,
    const fvMesh& mesh
)
:
    voidFractionModel(dict, mesh)
{}


Foam::scalar Foam::cfdDem::voidFractionModels::centre::addSolidVolume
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
