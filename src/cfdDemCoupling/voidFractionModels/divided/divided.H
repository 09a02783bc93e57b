/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     divided.H
    Purpose:  Volume-divided void-fraction model: each particle is split into
              equal-volume sub-points that are mapped to the cells holding
              them, optionally followed by conservative smoothing.
    License:  GPL-3.0-or-later

Description
    Sub-points: the centre and 14 points on a shell of radius s*r (6 on the
    axes, 8 on the diagonals).  Each sub-point carries V_i/n_i where n_i is
    the number of the particle's sub-points found in the mesh on any rank,
    so the particle volume is conserved exactly as long as one sub-point
    lies in the domain (sub-points beyond a wall give their share to the
    others).  Smoothing passes move solid volume between face neighbours,
    dV = k (alpha_N - alpha_P) min(V_P, V_N), k = 1/(2 nMaxFaces), which
    conserves the total and never creates a maximum.

Usage
    \verbatim
    voidFractionModel   divided;
    dividedCoeffs
    {
        subPointRadius  0.75;   // (0, 1]
        smoothingPasses 0;      // >= 0
    }
    \endverbatim
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_voidFractionModels_divided_H
#define vibroBed_voidFractionModels_divided_H

#include "voidFractionModel.H"

namespace Foam
{
namespace voidFractionModels
{

class divided
:
    public voidFractionModel
{
    scalar subPointRadius_;
    label smoothingPasses_;
    List<vector> offsets_;

    //- Sub-point cells and found counts, kept between calls
    mutable labelList subCells_;
    mutable List<int> found_;

    void smooth(scalarField& solidVolume) const;

public:

    TypeName("divided");

    divided(const dictionary& dict, const fvMesh& mesh);

    virtual ~divided() = default;

    virtual scalar addSolidVolume
    (
        const particleSet& parts,
        const labelList& centreCell,
        scalarField& solidVolume
    ) const;
};

} // End namespace voidFractionModels
} // End namespace Foam

#endif
