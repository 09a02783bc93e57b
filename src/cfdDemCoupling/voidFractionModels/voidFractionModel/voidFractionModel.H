/*---------------------------------------------------------------------------*\
    vibroBed: run-time-selectable mapping of the particle volume to the gas
              cells of the CFD-DEM coupling
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::voidFractionModel

Description
    Base class of the void-fraction models.  A model adds every particle's
    volume to the cells of this rank's mesh part; the coupling turns the
    sum into the void fraction

        eps_c = 1 - V_s,c/V_c

    The base class also finds the cell holding a point: per cell the face
    planes (outward unit normal and offset) and the cells sharing a face or
    a point with it are built once (the mesh is static), with a uniform grid
    of bins over the rank's bounding box (about one cell per bin).  A point
    is tried in its hint cell, then in those neighbours, then in the cells
    of its bin.  When every cell is convex with planar faces (blockMesh
    hexahedra) the face-plane test is exact and a point no candidate holds
    lies on another rank; otherwise the mesh octree decides.  Each test
    costs O(1), also for the particles of another rank that lie inside this
    rank's bounding box, as where a decomposition splits a column of cells.

Usage
    constant/couplingProperties:
    \verbatim
    voidFractionModel   divided;    // centre | divided
    dividedCoeffs
    {
        subPointRadius  0.75;       // sub-point shell radius/particle radius
        smoothingPasses 0;          // conservative explicit smoothing passes
    }
    \endverbatim

SourceFiles
    voidFractionModel.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_voidFractionModel_H
#define vibroBed_cfdDem_voidFractionModel_H

#include "fvMesh.H"
#include "dictionary.H"
#include "particleSet.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"
#include "boundBox.H"
#include <cmath>

namespace Foam
{
namespace cfdDem
{

class voidFractionModel
{
protected:

    const dictionary& dict_;
    const fvMesh& mesh_;

    //- This rank's mesh bounds
    boundBox bounds_;

    //- Last cell of each particle, indexed by LIGGGHTS tag (search hints;
    //  -1: none)
    mutable labelList tagCell_;

    //- Face planes of every cell, outward unit normal n and offset n.Cf,
    //  in compressed rows: cell c owns planeStart_[c] .. planeStart_[c+1]-1
    labelList planeStart_;
    vectorField planeN_;
    scalarField planeD_;

    //- Cells sharing a face (first) or a point with each cell: the
    //  candidates tried before the octree
    labelListList nearCells_;

    //- Is every cell convex with planar faces?  Then the face-plane test
    //  decides inside/outside exactly and the octree is never needed
    bool planeTestExact_;

    //- Uniform bins over bounds_ (about one cell each): per bin, in
    //  compressed rows, the cells whose bounding box overlaps it
    Vector<label> nBins_;
    vector binSize_;
    labelList binStart_;
    labelList binCells_;

    //- Points that needed the octree (neither the hint nor its neighbours)
    mutable label nTreeSearches_;

    //- Cell holding p, trying hint and its neighbours first; -1 if not here
    label locate(const point& p, const label hint) const;

    //- Fill the bins (constructor)
    void buildBins();

    //- Bin coordinate of x along direction d, clamped to the grid
    label binCoord(const scalar x, const direction d) const
    {
        const label i = label(std::floor((x - bounds_.min()[d])/binSize_[d]));
        return min(max(i, label(0)), nBins_[d] - 1);
    }

    //- Bin holding p
    label binIndex(const point& p) const
    {
        return binCoord(p.x(), 0)
          + nBins_.x()*(binCoord(p.y(), 1) + nBins_.y()*binCoord(p.z(), 2));
    }

    //- Does the sphere (p, r) lie inside the (convex) cell c?
    bool sphereInCell(const point& p, const scalar r, const label c) const
    {
        for (label k = planeStart_[c]; k < planeStart_[c + 1]; ++k)
        {
            if (planeD_[k] - (planeN_[k] & p) < r)
            {
                return false;
            }
        }
        return true;
    }

public:

    //- Runtime type information
    TypeName("voidFractionModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        voidFractionModel,
        dictionary,
        (const dictionary& dict, const fvMesh& mesh),
        (dict, mesh)
    );

    voidFractionModel(const dictionary& dict, const fvMesh& mesh);

    static autoPtr<voidFractionModel> New
    (
        const dictionary& dict,
        const fvMesh& mesh
    );

    virtual ~voidFractionModel() = default;

    //- Points located with the octree so far on this rank
    label nTreeSearches() const
    {
        return nTreeSearches_;
    }

    //- Cell of each particle centre on this rank (-1 elsewhere); the
    //  cells of the previous call (by particle tag) are the search hints
    void locateCentres
    (
        const particleSet& parts,
        labelList& cells
    ) const;

    //- Add particle volumes to solidVolume [m^3 per cell].  Must be called
    //  on all ranks (collective).  Returns the volume mapped on this rank.
    virtual scalar addSolidVolume
    (
        const particleSet& parts,
        const labelList& centreCell,
        scalarField& solidVolume
    ) const = 0;
};

} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //
