/*---------------------------------------------------------------------------*\
    vibroBed: volume-divided (sub-point) void-fraction model of the CFD-DEM
              coupling
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::voidFractionModels::divided

Description
    Each particle is split into equal-volume sub-points: the centre and 14
    points on a shell of radius s r (6 on the axes, 8 on the diagonals).
    Each sub-point carries V_i/n_i, n_i the number of the particle's
    sub-points found in the mesh on any rank, so the particle volume is
    conserved exactly as long as one sub-point lies in the domain
    (sub-points beyond a wall give their share to the others).

    Optional smoothing passes then move solid volume between face
    neighbours,

        dV = k (alpha_N - alpha_P) min(V_P, V_N),  k = 1/(2 nMaxFaces)

    which conserves the total and never creates a maximum.

Usage
    constant/couplingProperties:
    \verbatim
    voidFractionModel   divided;
    dividedCoeffs               // optional
    {
        subPointRadius  0.75;   // s, in (0, 1], default 0.75
        smoothingPasses 0;      // >= 0, default 0
    }
    \endverbatim

SourceFiles
    divided.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_voidFractionModels_divided_H
#define vibroBed_cfdDem_voidFractionModels_divided_H

#include "voidFractionModel.H"

namespace Foam
{
namespace cfdDem
{
namespace voidFractionModels
{

class divided
:
    public voidFractionModel
{
    // Private data

        //- Sub-point shell radius / particle radius
        scalar subPointRadius_;

        //- Number of smoothing passes
        label smoothingPasses_;

        //- Sub-point offsets on the unit sphere (centre first)
        List<vector> offsets_;

        //- Sub-point cells and found counts, kept between calls
        mutable labelList subCells_;
        mutable labelList found_;


    // Private Member Functions

        //- Conservative smoothing of the solid volume
        void smooth(scalarField& solidVolume) const;


public:

    //- Runtime type information
    TypeName("divided");


    // Constructors

        divided(const dictionary& dict, const fvMesh& mesh);


    //- Destructor
    virtual ~divided() = default;


    // Member Functions

        //- Add particle volumes to solidVolume [m^3 per cell] (collective);
        //  returns the volume mapped on this rank
        virtual scalar addSolidVolume
        (
            const particleSet& parts,
            const labelList& centreCell,
            scalarField& solidVolume
        ) const;
};

} // End namespace voidFractionModels
} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //
