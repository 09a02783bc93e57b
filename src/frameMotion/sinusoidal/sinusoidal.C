/*---------------------------------------------------------------------------*\
    vibroBed: sinusoidal vibration of the container
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "sinusoidal.H"
#include "coeffRange.H"
#include "mathematicalConstants.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace frameMotionModels
{
    defineTypeNameAndDebug(sinusoidal, 0);
    addToRunTimeSelectionTable(frameMotionModel, sinusoidal, dictionary);
}
}


Foam::frameMotionModels::sinusoidal::sinusoidal
(
    const dictionary& dict,
    const Time& runTime
)
:
    frameMotionModel(typeName, dict, runTime),
    amplitude_
    (
        readCheckedCoeff<scalar>(coeffs_, "amplitude", coeffRange::atLeast(0))
    ),
    frequency_
    (
        readCheckedCoeff<scalar>(coeffs_, "frequency", coeffRange::above(0))
    ),
    phase_(coeffs_.getOrDefault<scalar>("phase", 0)),
    startTime_(coeffs_.getOrDefault<scalar>("startTime", 0)),
    rampPeriods_
    (
        readCheckedCoeff<scalar>
        (
            coeffs_, "rampPeriods", coeffRange::atLeast(0), 0
        )
    )
{
    readDirection();

    const scalar w = constant::mathematical::twoPi*frequency_;
    Info<< "    amplitude " << amplitude_ << " m, frequency " << frequency_
        << " Hz, phase " << phase_ << " rad, direction " << direction_
        << ", startTime " << startTime_ << " s, rampPeriods "
        << rampPeriods_ << nl
        << "    peak acceleration A w^2 = " << amplitude_*w*w << " m/s^2"
        << endl;
}


void Foam::frameMotionModels::sinusoidal::ramp
(
    const scalar t,
    scalar& r,
    scalar& dr
) const
{
    r = 1;
    dr = 0;
    if (rampPeriods_ > 0)
    {
        const scalar tRamp = rampPeriods_/frequency_;
        if (t - startTime_ < tRamp)
        {
            r = (t - startTime_)/tRamp;
            dr = 1/tRamp;
        }
    }
}


Foam::vector Foam::frameMotionModels::sinusoidal::displacement
(
    const scalar t
) const
{
    if (t < startTime_)
    {
        return Zero;
    }
    scalar r, dr;
    ramp(t, r, dr);
    const scalar w = constant::mathematical::twoPi*frequency_;
    return amplitude_*r*Foam::sin(w*(t - startTime_) + phase_)*direction_;
}


Foam::vector Foam::frameMotionModels::sinusoidal::velocity
(
    const scalar t
) const
{
    if (t < startTime_)
    {
        return Zero;
    }
    scalar r, dr;
    ramp(t, r, dr);
    const scalar w = constant::mathematical::twoPi*frequency_;
    const scalar arg = w*(t - startTime_) + phase_;
    return
        amplitude_*(dr*Foam::sin(arg) + r*w*Foam::cos(arg))*direction_;
}


Foam::vector Foam::frameMotionModels::sinusoidal::acceleration
(
    const scalar t
) const
{
    if (t < startTime_)
    {
        return Zero;
    }
    scalar r, dr;
    ramp(t, r, dr);
    const scalar w = constant::mathematical::twoPi*frequency_;
    const scalar arg = w*(t - startTime_) + phase_;
    return
        amplitude_*(2*dr*w*Foam::cos(arg) - r*w*w*Foam::sin(arg))
       *direction_;
}
