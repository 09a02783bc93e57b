/*---------------------------------------------------------------------------*\
    vibroBed: CFD-DEM void fraction with each particle's whole volume in the
              cell holding its centre
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::voidFractionModels::centre

Description
        eps_c = 1 - sum_{i: x_i in c} V_i/V_c

    Cheap; noisy when cells are not several particle diameters wide, and it
    can overfill a small cell (the coupling then stops with the cell's
    numbers).  A particle whose centre lies outside the mesh adds nothing.

Usage
    constant/couplingProperties:
    \verbatim
    voidFractionModel   centre;
    \endverbatim

SourceFiles
    centre.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_voidFractionModels_centre_H
#define vibroBed_cfdDem_voidFractionModels_centre_H

#include "voidFractionModel.H"

namespace Foam
{
namespace cfdDem
{
namespace voidFractionModels
{

class centre
:
    public voidFractionModel
{
public:

    //- Runtime type information
    TypeName("centre");


    // Constructors

        centre(const dictionary& dict, const fvMesh& mesh);


    //- Destructor
    virtual ~centre() = default;


    // Member Functions

        //- Add particle volumes to solidVolume [m^3 per cell]; returns the
        //  volume mapped on this rank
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
