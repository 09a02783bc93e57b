/*---------------------------------------------------------------------------*\
    vibroBed: base class of the CFD-DEM void-fraction models: selection and
              the particle-to-cell search
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "voidFractionModel.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(voidFractionModel, 0);
    defineRunTimeSelectionTable(voidFractionModel, dictionary);
}
}


Foam::cfdDem::voidFractionModel::voidFractionModel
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

    // face planes per cell (the mesh is static): the inside test of every
    // particle and sub-point reads these instead of recomputing normals
    const cellList& cells = mesh_.cells();
    const vectorField& Sf = mesh_.faceAreas();
    const vectorField& Cf = mesh_.faceCentres();
    const labelUList& own = mesh_.faceOwner();
    planeStart_.setSize(mesh_.nCells() + 1);
    label nPlanes = 0;
    forAll(cells, c)
    {
        planeStart_[c] = nPlanes;
        nPlanes += cells[c].size();
    }
    planeStart_[mesh_.nCells()] = nPlanes;
    planeN_.setSize(nPlanes);
    planeD_.setSize(nPlanes);
    forAll(cells, c)
    {
        label k = planeStart_[c];
        for (const label f : cells[c])
        {
            const vector n = (own[f] == c ? 1 : -1)*Sf[f]/mag(Sf[f]);
            planeN_[k] = n;
            planeD_[k] = n & Cf[f];
            ++k;
        }
    }

    // face neighbours, then the other cells sharing a point: a sub-point
    // within a particle radius of its centre lies in one of them
    const labelListList& cellCells = mesh_.cellCells();
    const labelListList& cellPoints = mesh_.cellPoints();
    const labelListList& pointCells = mesh_.pointCells();
    nearCells_.setSize(mesh_.nCells());
    forAll(nearCells_, c)
    {
        DynamicList<label> near(cellCells[c]);
        for (const label pt : cellPoints[c])
        {
            for (const label nb : pointCells[pt])
            {
                if (nb != c && !near.found(nb))
                {
                    near.append(nb);
                }
            }
        }
        nearCells_[c].transfer(near);
    }
}


Foam::autoPtr<Foam::cfdDem::voidFractionModel>
Foam::cfdDem::voidFractionModel::New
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


Foam::label Foam::cfdDem::voidFractionModel::locate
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
        for (const label nb : nearCells_[hint])
        {
            if (sphereInCell(p, 0, nb))
            {
                return nb;
            }
        }
    }
    return mesh_.findCell(p, polyMesh::FACE_DIAG_TRIS);
}


void Foam::cfdDem::voidFractionModel::locateCentres
(
    const particleSet& parts,
    labelList& cells
) const
{
    const label n = parts.size();
    cells.setSize(n);
    label maxTag = -1;
    for (label i = 0; i < n; ++i) maxTag = max(maxTag, parts.tag[i]);
    if (maxTag >= tagCell_.size())
    {
        // tags are LIGGGHTS atom ids (dense with 'atom_modify map array')
        const label old = tagCell_.size();
        tagCell_.setSize(max(maxTag + 1, 2*old));
        for (label t = old; t < tagCell_.size(); ++t) tagCell_[t] = -1;
    }
    for (label i = 0; i < n; ++i)
    {
        const label t = parts.tag[i];
        cells[i] = locate(parts.x[i], t >= 0 ? tagCell_[t] : -1);
        if (t >= 0) tagCell_[t] = cells[i];
    }
}


// ************************************************************************* //
