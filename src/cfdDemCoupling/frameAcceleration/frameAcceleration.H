/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     frameAcceleration.H
    Purpose:  The container-frame acceleration that feeds g_eff(t) to both
              the gas and LIGGGHTS' gravity.
    License:  GPL-3.0-or-later

Description
    When vibroBed's libvibroBedFrameMotion is built (VIBROBED_HAVE_FRAMEMOTION
    defined by Make/options), this wraps Foam::frameMotionModel, so every
    model of constant/frameMotionProperties (none | sinusoidal | table) is
    available.  Without it, a local evaluation of the "none" and
    "sinusoidal" entries of the same dictionary is used:
        z(t) = A r(t) sin(2 pi f (t - t0) + phi),  a = d2z/dt2 e_v,
    with r(t) the linear amplitude ramp over rampPeriods (its derivatives
    are neglected, as the ramp is slow).  g_eff = g - a.
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_frameAcceleration_H
#define vibroBed_frameAcceleration_H

#include "Time.H"
#include "autoPtr.H"
#include "vector.H"

#ifdef VIBROBED_HAVE_FRAMEMOTION
#include "frameMotionModel.H"
#endif

namespace Foam
{

class frameAcceleration
{
#ifdef VIBROBED_HAVE_FRAMEMOTION
    autoPtr<frameMotionModel> model_;
#else
    word type_;
    scalar A_, f_, phi_, t0_, ramp_;
    vector e_;
#endif

public:

    frameAcceleration(const Time& runTime, const vector& g);

    //- Frame acceleration [m/s^2]
    vector acceleration(const scalar t) const;

    //- Frame displacement [m]
    vector displacement(const scalar t) const;

    //- Vibration period [s], 0 if none
    scalar period() const;

    vector gEffective(const vector& g, const scalar t) const
    {
        return g - acceleration(t);
    }

    //- Which implementation is in use
    static const char* implementation();
};

} // End namespace Foam

#endif
