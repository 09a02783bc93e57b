/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     voidFractionModel.H
    Purpose:  Run-time-selectable mapping of particle volume to gas cells
              (the void fraction epsilon = 1 - solid volume / cell volume).
    License:  GPL-3.0-or-later

Description
    Base class.  A model adds every particle's volume to the cells of this
    rank's mesh part; the coupling turns the sum into the void fraction.

Usage
    In constant/couplingProperties:
    \verbatim
    voidFractionModel   divided;    // centre | divided
    dividedCoeffs
    {
        subPointRadius  0.75;       // sub-point shell radius / particle radius
        smoothingPasses 0;          // conservative explicit smoothing passes
    }
    \endverbatim
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_voidFractionModel_H
#define vibroBed_voidFractionModel_H

#include "fvMesh.H"
#include "dictionary.H"
#include "particleSet.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"
#include "boundBox.H"
#include "Map.H"

namespace Foam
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

    //- Cell holding p, trying hint and its neighbours first; -1 if not here
    label locate(const point& p, const label hint) const;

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

    //- Cell of each particle centre on this rank (-1 elsewhere);
    //  oldCell (may be empty) holds hints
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

} // End namespace Foam

#endif
