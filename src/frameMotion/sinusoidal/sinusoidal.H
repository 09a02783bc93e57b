/*---------------------------------------------------------------------------*\
    vibroBed: sinusoidal vibration of the container
    License: GPL-3.0-or-later

Class
    Foam::frameMotionModels::sinusoidal

Description
    Harmonic translation along e_v, switched on at t0 and optionally ramped:

        x(t) = A r(t) sin(w (t - t0) + phi) e_v,  w = 2 pi f,  t >= t0
        r(t) = min(1, (t - t0)/(N_ramp T)),       T = 1/f
                                                  (r = 1 if N_ramp = 0)

    and x = 0 before t0.  Velocity and acceleration are the exact time
    derivatives of x (including the ramp term).  Without ramp
    a(t) = -A w^2 sin(w (t - t0) + phi) e_v.

Usage
    \verbatim
    frameMotion     sinusoidal;
    sinusoidalCoeffs
    {
        amplitude   4.5e-3;     // [m]   > 0
        frequency   5;          // [Hz]  > 0
        phase       0;          // [rad] optional, default 0
        direction   (0 1 0);    // optional, default -g/|g|
        startTime   0;          // [s]   optional, default 0
        rampPeriods 0;          // optional, >= 0, default 0
    }
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_frameMotionModels_sinusoidal_H
#define vibroBed_frameMotionModels_sinusoidal_H

#include "frameMotionModel.H"

namespace Foam
{
namespace frameMotionModels
{

class sinusoidal
:
    public frameMotionModel
{
    // Coefficients

        scalar amplitude_;
        scalar frequency_;
        scalar phase_;
        scalar startTime_;
        scalar rampPeriods_;

    //- Ramp factor and its time derivative at t (t >= t0)
    void ramp(const scalar t, scalar& r, scalar& dr) const;

public:

    TypeName("sinusoidal");

    sinusoidal(const dictionary& dict, const Time& runTime);

    virtual ~sinusoidal() = default;

    virtual vector displacement(const scalar t) const;
    virtual vector velocity(const scalar t) const;
    virtual vector acceleration(const scalar t) const;

    virtual scalar period() const
    {
        return 1.0/frequency_;
    }

    scalar amplitude() const
    {
        return amplitude_;
    }

    scalar frequency() const
    {
        return frequency_;
    }
};

} // End namespace frameMotionModels
} // End namespace Foam

#endif
