/*---------------------------------------------------------------------------*\
    vibroBed: sinusoidal vibration of the container
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "sinusoidal.H"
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
    amplitude_(coeffs_.get<scalar>("amplitude")),
    frequency_(coeffs_.get<scalar>("frequency")),
    phase_(coeffs_.getOrDefault<scalar>("phase", 0)),
    startTime_(coeffs_.getOrDefault<scalar>("startTime", 0)),
    rampPeriods_(coeffs_.getOrDefault<scalar>("rampPeriods", 0))
{
    if (amplitude_ < 0)
    {
        FatalIOErrorInFunction(coeffs_)
            << "Entry amplitude must be >= 0, got " << amplitude_
            << exit(FatalIOError);
    }
    if (frequency_ <= 0)
    {
        FatalIOErrorInFunction(coeffs_)
            << "Entry frequency must be > 0, got " << frequency_
            << exit(FatalIOError);
    }
    if (rampPeriods_ < 0)
    {
        FatalIOErrorInFunction(coeffs_)
            << "Entry rampPeriods must be >= 0, got " << rampPeriods_
            << exit(FatalIOError);
    }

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
