/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     centre.H
    Purpose:  Void-fraction model that puts each particle's whole volume in
              the cell holding its centre.
    License:  GPL-3.0-or-later

Description
    eps_c = 1 - sum_{i: x_i in c} V_i / V_c.
    Cheap; noisy when cells are not several particle diameters wide, and it
    can overfill a small cell (the coupling stops with numbers if eps <= 0).

Usage
    \verbatim
    voidFractionModel   centre;
    \endverbatim
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_voidFractionModels_centre_H
#define vibroBed_voidFractionModels_centre_H

#include "voidFractionModel.H"

namespace Foam
{
namespace voidFractionModels
{

class centre
:
    public voidFractionModel
{
public:

    TypeName("centre");

    centre(const dictionary& dict, const fvMesh& mesh);

    virtual ~centre() = default;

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
