/*---------------------------------------------------------------------------*\
    vibroBed: the particle data one CFD-DEM coupling step works on
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::particleSet

Description
    Every particle (parcel) of the DEM run, gathered from all ranks in the
    same order on every rank, plus which slice of it this rank's LIGGGHTS
    owns.  Filled by liggghtsBridge::gather.

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_particleSet_H
#define vibroBed_cfdDem_particleSet_H

#include "pointField.H"
#include "vectorField.H"
#include "scalarField.H"
#include "labelList.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace cfdDem
{

struct particleSet
{
    //- Positions [m]
    pointField x;

    //- Velocities [m/s]
    vectorField v;

    //- Parcel diameters [m] (what LIGGGHTS sees in contacts)
    scalarField d;

    //- Parcel densities [kg/m^3]
    scalarField rho;

    //- LIGGGHTS atom ids
    labelList tag;

    //- First index and number of the particles owned by this rank's DEM
    label localStart = 0;
    label localSize = 0;

    label size() const
    {
        return x.size();
    }

    //- Parcel volume [m^3]
    scalar volume(const label i) const
    {
        return constant::mathematical::pi/6.0*d[i]*d[i]*d[i];
    }
};

} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //
