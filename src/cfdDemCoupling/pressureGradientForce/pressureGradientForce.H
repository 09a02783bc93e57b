/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     pressureGradientForce.H
    Purpose:  Pressure-gradient (buoyancy) force on a particle,
              F_p = -V_p grad(p), p the full gas pressure [Pa].
    License:  GPL-3.0-or-later

Description
    With the gas momentum written as -eps grad(p) ("set I"), the pressure
    gradient acts on the particles through this force; in hydrostatic gas
    it is the Archimedes buoyancy -V_p rho_g g_eff, and in a bed carried by
    the gas it is the larger part of the support.  Evaluated with the cell
    value of grad(p) of the cell holding the particle centre.

Usage
    In constant/couplingProperties:
    \verbatim
    pressureGradientForce   on;     // on | off
    \endverbatim
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_pressureGradientForce_H
#define vibroBed_pressureGradientForce_H

#include "dictionary.H"
#include "vector.H"
#include "Switch.H"

namespace Foam
{

class pressureGradientForce
{
    Switch active_;

public:

    explicit pressureGradientForce(const dictionary& dict)
    :
        active_(dict.getOrDefault<Switch>("pressureGradientForce", true))
    {}

    bool active() const { return active_; }

    //- Force [N] on a parcel of volume V [m^3]; gradp in [Pa/m]
    vector force(const scalar V, const vector& gradp) const
    {
        return active_ ? vector(-V*gradp) : vector(Zero);
    }
};

} // End namespace Foam

#endif
