/*---------------------------------------------------------------------------*\
    vibroBed: base class of the CFD-DEM void-fraction models: selection and
              the particle-to-cell search
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "voidFractionModel.H"
#include "indexedOctree.H"
#include "treeDataCell.H"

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
    bounds_(mesh.points(), false),
    planeTestExact_(false),
    nTreeSearches_(0)
{
    // tolerance for points on the outer faces
    bounds_.inflate(1e-9);

    // tetBasePtIs() is collective, and later only the ranks that hold a
    // particle search: build it on every rank now
    (void)mesh_.tetBasePtIs();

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

    // is the plane test exact: every cell convex, every face planar?
    const faceList& faces = mesh_.faces();
    const pointField& pts = mesh_.points();
    const labelListList& cellPoints = mesh_.cellPoints();
    planeTestExact_ = true;
    forAll(cells, c)
    {
        const boundBox cellBox(pts, cellPoints[c], false);
        const scalar tol = 1e-8*mag(cellBox.span());
        label k = planeStart_[c];
        for (const label f : cells[c])
        {
            for (const label pt : cellPoints[c])
            {
                if (planeD_[k] - (planeN_[k] & pts[pt]) < -tol)
                {
                    planeTestExact_ = false;
                }
            }
            for (const label pt : faces[f])
            {
                if (mag(planeD_[k] - (planeN_[k] & pts[pt])) > tol)
                {
                    planeTestExact_ = false;
                }
            }
            ++k;
        }
    }
    buildBins();
    if (!planeTestExact_)
    {
        // the octree only where the plane test cannot decide
        (void)mesh_.cellTree();
    }
    Info<< "Particle search: hint cell, its neighbours, then "
        << nBins_ << " bins"
        << (
               returnReduce(planeTestExact_, andOp<bool>())
             ? "; convex cells with planar faces: the face-plane test is exact"
             : "; then the octree where the face-plane test cannot decide"
           )
        << endl;

    // face neighbours, then the other cells sharing a point: a sub-point
    // within a particle radius of its centre lies in one of them
    const labelListList& cellCells = mesh_.cellCells();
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


void Foam::cfdDem::voidFractionModel::buildBins()
{
    // about one cell per bin: a uniform grid over this rank's bounds, each
    // bin listing the cells whose bounding box overlaps it
    const label nCells = mesh_.nCells();
    const vector span = bounds_.span();
    scalar h = GREAT;
    if (nCells > 0)
    {
        h = 0;
        const scalarField& V = mesh_.cellVolumes();
        for (const scalar v : V) h += v;
        h = Foam::cbrt(h/nCells);
    }
    for (direction d = 0; d < 3; ++d)
    {
        nBins_[d] =
            (nCells > 0) ? max(label(1), label(std::ceil(span[d]/h))) : 1;
        binSize_[d] = max(span[d]/nBins_[d], VSMALL);
    }

    const pointField& pts = mesh_.points();
    const labelListList& cellPoints = mesh_.cellPoints();
    List<Vector<label>> lo(nCells), hi(nCells);
    labelList count(nBins_.x()*nBins_.y()*nBins_.z(), 0);
    for (label c = 0; c < nCells; ++c)
    {
        const boundBox cellBox(pts, cellPoints[c], false);
        for (direction d = 0; d < 3; ++d)
        {
            lo[c][d] = binCoord(cellBox.min()[d], d);
            hi[c][d] = binCoord(cellBox.max()[d], d);
        }
        for (label k = lo[c].z(); k <= hi[c].z(); ++k)
        for (label j = lo[c].y(); j <= hi[c].y(); ++j)
        for (label i = lo[c].x(); i <= hi[c].x(); ++i)
        {
            ++count[i + nBins_.x()*(j + nBins_.y()*k)];
        }
    }
    binStart_.setSize(count.size() + 1);
    binStart_[0] = 0;
    forAll(count, b)
    {
        binStart_[b + 1] = binStart_[b] + count[b];
    }
    binCells_.setSize(binStart_.last());
    count = 0;
    for (label c = 0; c < nCells; ++c)
    {
        for (label k = lo[c].z(); k <= hi[c].z(); ++k)
        for (label j = lo[c].y(); j <= hi[c].y(); ++j)
        for (label i = lo[c].x(); i <= hi[c].x(); ++i)
        {
            const label b = i + nBins_.x()*(j + nBins_.y()*k);
            binCells_[binStart_[b] + count[b]++] = c;
        }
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
    // the bins: a point of another rank inside this rank's bounding box (a
    // decomposition that does not split between whole columns) has no
    // candidate there, or fails their plane tests, in O(1)
    const label b = binIndex(p);
    for (label k = binStart_[b]; k < binStart_[b + 1]; ++k)
    {
        if (sphereInCell(p, 0, binCells_[k]))
        {
            return binCells_[k];
        }
    }
    if (planeTestExact_)
    {
        return -1;
    }
    // cells the plane test cannot decide (non-convex or warped): the
    // octree, not polyMesh::findCell, which with FACE_DIAG_TRIS scans every
    // cell centre and then every cell
    ++nTreeSearches_;
    return mesh_.cellTree().findInside(p);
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
