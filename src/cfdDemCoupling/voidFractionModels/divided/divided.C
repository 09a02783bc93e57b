/*---------------------------------------------------------------------------*\
    vibroBed: volume-divided void-fraction model of the CFD-DEM coupling
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "divided.H"
#include "addToRunTimeSelectionTable.H"
#include "volFields.H"
#include "Pstream.H"
#include "coeffRange.H"

namespace Foam
{
namespace cfdDem
{
namespace voidFractionModels
{
    defineTypeNameAndDebug(divided, 0);
    addToRunTimeSelectionTable(voidFractionModel, divided, dictionary);
}
}
}


Foam::cfdDem::voidFractionModels::divided::divided
(
    const dictionary& dict,
    const fvMesh& mesh
)
:
    voidFractionModel(dict, mesh),
    subPointRadius_
    (
        readCheckedCoeff<scalar>
        (
            dict.optionalSubDict(typeName + "Coeffs"), "subPointRadius",
            coeffRange::aboveAtMost(0, 1), 0.75
        )
    ),
    smoothingPasses_
    (
        readCheckedCoeff<label>
        (
            dict.optionalSubDict(typeName + "Coeffs"), "smoothingPasses",
            coeffRange::atLeast(0), 0
        )
    ),
    offsets_()
{
    offsets_.append(Zero);
    for (direction c = 0; c < 3; ++c)
    {
        vector e(Zero);
        e[c] = 1;
        offsets_.append(e);
        offsets_.append(-e);
    }
    const scalar s = 1/Foam::sqrt(3.0);
    for (int i = 0; i < 8; ++i)
    {
        offsets_.append
        (
            vector((i & 1 ? s : -s), (i & 2 ? s : -s), (i & 4 ? s : -s))
        );
    }
}


void Foam::cfdDem::voidFractionModels::divided::smooth
(
    scalarField& solidVolume
) const
{
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    const scalarField& V = mesh_.V();

    label maxFaces = 1;
    for (const cell& c : mesh_.cells()) maxFaces = max(maxFaces, c.size());
    reduce(maxFaces, maxOp<label>());
    const scalar k = 1.0/(2*maxFaces);

    volScalarField alpha
    (
        IOobject("vibroBedSmoothAlpha", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimless, Zero),
        "zeroGradient"
    );
    volScalarField vol
    (
        IOobject("vibroBedSmoothV", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimless, Zero),
        "zeroGradient"
    );
    vol.primitiveFieldRef() = V;
    vol.correctBoundaryConditions();

    for (label pass = 0; pass < smoothingPasses_; ++pass)
    {
        alpha.primitiveFieldRef() = solidVolume/V;
        alpha.correctBoundaryConditions();

        scalarField dV(solidVolume.size(), Zero);
        forAll(nei, facei)
        {
            const label P = own[facei], N = nei[facei];
            const scalar t =
                k*(alpha[N] - alpha[P])*min(V[P], V[N]);
            dV[P] += t;
            dV[N] -= t;
        }
        forAll(mesh_.boundary(), patchi)
        {
            const fvPatch& pp = mesh_.boundary()[patchi];
            if (!pp.coupled()) continue;
            const scalarField aN
            (
                alpha.boundaryField()[patchi].patchNeighbourField()
            );
            const scalarField vN
            (
                vol.boundaryField()[patchi].patchNeighbourField()
            );
            const labelUList& fc = pp.faceCells();
            forAll(fc, j)
            {
                const label P = fc[j];
                dV[P] += k*(aN[j] - alpha[P])*min(V[P], vN[j]);
            }
        }
        solidVolume += dV;
    }
}


Foam::scalar Foam::cfdDem::voidFractionModels::divided::addSolidVolume
(
    const particleSet& parts,
    const labelList& centreCell,
    scalarField& solidVolume
) const
{
    const label n = parts.size();
    const label nSub = offsets_.size();

    // pass 1: locate sub-points and count those found on this rank
    labelList& cells = subCells_;
    cells.setSize(n*nSub);
    cells = -1;
    labelList& found = found_;
    found.setSize(n);
    found = 0;
    for (label i = 0; i < n; ++i)
    {
        const scalar rs = 0.5*parts.d[i]*subPointRadius_;
        const point& xc = parts.x[i];
        if (!bounds_.overlaps(xc, sqr(rs)))
        {
            continue;
        }
        label hint = centreCell[i];
        if (hint >= 0 && sphereInCell(xc, rs, hint))
        {
            // every sub-point lies in the centre cell
            for (label s = 0; s < nSub; ++s) cells[i*nSub + s] = hint;
            found[i] = nSub;
            continue;
        }
        // with a centre cell, every sub-point lies in it or a cell sharing a
        // point with it (nearCells_); without one, chain the last hit
        const bool chain = (hint < 0);
        for (label s = 0; s < nSub; ++s)
        {
            const label c = locate(xc + rs*offsets_[s], hint);
            cells[i*nSub + s] = c;
            if (c >= 0)
            {
                ++found[i];
                if (chain) hint = c;
            }
        }
    }

    // total found over all ranks
    Pstream::listCombineGather(found, plusEqOp<label>());
    Pstream::listCombineScatter(found);

    // pass 2: equal shares of the found sub-points
    scalar mapped = 0;
    for (label i = 0; i < n; ++i)
    {
        if (found[i] == 0) continue;
        const scalar share = parts.volume(i)/found[i];
        for (label s = 0; s < nSub; ++s)
        {
            const label c = cells[i*nSub + s];
            if (c >= 0)
            {
                solidVolume[c] += share;
                mapped += share;
            }
        }
    }

    if (smoothingPasses_ > 0)
    {
        smooth(solidVolume);
    }

    return mapped;
}


// ************************************************************************* //
