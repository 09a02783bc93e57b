/*---------------------------------------------------------------------------*\
    vibroBed: pressure-gradient (buoyancy) force on a particle of the
              CFD-DEM coupling
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::pressureGradientForce

Description
        F_p = -V_p grad(p)

    with p the full gas pressure [Pa].  With the gas momentum written with
    -eps grad(p) (model A, "set I" of Zhou et al. 2010) the pressure
    gradient acts on the particles through this force; in hydrostatic gas
    it is the Archimedes buoyancy -V_p rho_g g_eff, and in a bed carried by
    the gas it is the larger part of the support.  Evaluated with the cell
    value of grad(p) of the cell holding the particle centre.

    Reference:
        Zhou, Z. Y., Kuang, S. B., Chu, K. W., Yu, A. B. (2010). Discrete
        particle simulation of particle-fluid flow: model formulations and
        their applicability. J. Fluid Mech. 661, 482-510.

Usage
    constant/couplingProperties:
    \verbatim
    pressureGradientForce   on;     // on | off, default on
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_pressureGradientForce_H
#define vibroBed_cfdDem_pressureGradientForce_H

#include "dictionary.H"
#include "vector.H"
#include "Switch.H"

namespace Foam
{
namespace cfdDem
{

class pressureGradientForce
{
    // Private data

        Switch active_;


public:

    // Constructors

        explicit pressureGradientForce(const dictionary& dict)
        :
            active_(dict.getOrDefault<Switch>("pressureGradientForce", true))
        {}


    // Member Functions

        bool active() const
        {
            return active_;
        }

        //- Force [N] on a parcel of volume V [m^3]; gradp in [Pa/m]
        vector force(const scalar V, const vector& gradp) const
        {
            return active_ ? vector(-V*gradp) : vector(Zero);
        }
};

} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //
