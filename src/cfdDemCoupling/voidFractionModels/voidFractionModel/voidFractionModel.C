/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     voidFractionModel.C
    Purpose:  Base class of the void-fraction models: selection and the
              particle-to-cell search.
    License:  GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "voidFractionModel.H"

namespace Foam
{
    defineTypeNameAndDebug(voidFractionModel, 0);
    defineRunTimeSelectionTable(voidFractionModel, dictionary);
}


Foam::voidFractionModel::voidFractionModel
(
    const dictionary& dict,
    const fvMesh& mesh
)
:
    dict_(dict),
    mesh_(mesh),
    bounds_(mesh.points(), false)
{
    // tolerance for points on the outer faces
    bounds_.inflate(1e-9);

    // build the search data on every rank now: tetBasePtIs() is collective,
    // and later only the ranks that hold a particle search
    (void)mesh_.tetBasePtIs();
    (void)mesh_.cellTree();
}


Foam::autoPtr<Foam::voidFractionModel> Foam::voidFractionModel::New
(
    const dictionary& dict,
    const fvMesh& mesh
)
{
    const word modelType(dict.get<word>("voidFractionModel"));

    Info<< "Selecting voidFractionModel " << modelType << endl;

    auto cstrIter = dictionaryConstructorTablePtr_->cfind(modelType);

    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "Unknown voidFractionModel " << modelType << nl
            << "Valid models: " << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }

    return autoPtr<voidFractionModel>(cstrIter()(dict, mesh));
}


Foam::label Foam::voidFractionModel::locate
(
    const point& p,
    const label hint
) const
{
    if (!bounds_.contains(p))
    {
        return -1;
    }
    if (hint >= 0)
    {
        // face-plane test: exact for convex cells with planar faces (the
        // hexahedra of blockMesh); anything else falls back to the octree
        if (sphereInCell(p, 0, hint))
        {
            return hint;
        }
        for (const label nb : mesh_.cellCells()[hint])
        {
            if (sphereInCell(p, 0, nb))
            {
                return nb;
            }
        }
    }
    return mesh_.findCell(p, polyMesh::FACE_DIAG_TRIS);
}


bool Foam::voidFractionModel::sphereInCell
(
    const point& p,
    const scalar r,
    const label c
) const
{
    const vectorField& Sf = mesh_.faceAreas();
    const vectorField& Cf = mesh_.faceCentres();
    const labelUList& own = mesh_.faceOwner();
    for (const label f : mesh_.cells()[c])
    {
        const vector n = (own[f] == c ? 1 : -1)*Sf[f]/mag(Sf[f]);
        if (((Cf[f] - p) & n) < r)
        {
            return false;
        }
    }
    return true;
}


void Foam::voidFractionModel::locateCentres
(
    const particleSet& parts,
    labelList& cells
) const
{
    const label n = parts.size();
    cells.setSize(n);
    Map<label> newTagCell(2*n);
    for (label i = 0; i < n; ++i)
    {
        const label hint = tagCell_.lookup(parts.tag[i], -1);
        cells[i] = locate(parts.x[i], hint);
        if (cells[i] >= 0)
        {
            newTagCell.insert(parts.tag[i], cells[i]);
        }
    }
    tagCell_.transfer(newTagCell);
}


// ************************************************************************* //
