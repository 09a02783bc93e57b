/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     frameAcceleration.C
    Purpose:  Frame acceleration for the CFD-DEM solver (wrapper around
              frameMotionModel, or a local sinusoidal fallback).
    License:  GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "frameAcceleration.H"
#include "IOdictionary.H"
#include "mathematicalConstants.H"

using Foam::constant::mathematical::twoPi;

#ifdef VIBROBED_HAVE_FRAMEMOTION

Foam::frameAcceleration::frameAcceleration(const Time& runTime, const vector&)
:
    model_(frameMotionModel::New(runTime))
{}

Foam::vector Foam::frameAcceleration::acceleration(const scalar t) const
{
    return model_->acceleration(t);
}

Foam::vector Foam::frameAcceleration::displacement(const scalar t) const
{
    return model_->displacement(t);
}

Foam::scalar Foam::frameAcceleration::period() const
{
    return model_->period();
}

const char* Foam::frameAcceleration::implementation()
{
    return "frameMotionModel (libvibroBedFrameMotion)";
}

#else

Foam::frameAcceleration::frameAcceleration
(
    const Time& runTime,
    const vector& g
)
:
    type_("none"),
    A_(0), f_(0), phi_(0), t0_(0), ramp_(0),
    e_(Zero)
{
    IOobject io
    (
        "frameMotionProperties",
        runTime.constant(),
        runTime,
        IOobject::MUST_READ,
        IOobject::NO_WRITE
    );
    if (!io.typeHeaderOk<IOdictionary>(true))
    {
        return;
    }
    IOdictionary dict(io);
    type_ = dict.get<word>("frameMotion");
    if (type_ == "none")
    {
        return;
    }
    if (type_ != "sinusoidal")
    {
        FatalIOErrorInFunction(dict)
            << "frameMotion " << type_ << " needs libvibroBedFrameMotion; "
            << "this build only evaluates none and sinusoidal"
            << exit(FatalIOError);
    }
    const dictionary& c = dict.subDict("sinusoidalCoeffs");
    A_ = c.get<scalar>("amplitude");
    f_ = c.get<scalar>("frequency");
    phi_ = c.getOrDefault<scalar>("phase", 0);
    t0_ = c.getOrDefault<scalar>("startTime", 0);
    ramp_ = c.getOrDefault<scalar>("rampPeriods", 0);
    e_ = c.getOrDefault<vector>("direction", -g/max(mag(g), VSMALL));
    if (mag(e_) < SMALL)
    {
        FatalIOErrorInFunction(c) << "direction " << e_ << " is zero"
            << exit(FatalIOError);
    }
    e_ /= mag(e_);
    if (A_ < 0)
    {
        FatalIOErrorInFunction(c) << "amplitude " << A_ << " < 0"
            << exit(FatalIOError);
    }
    if (f_ <= 0)
    {
        FatalIOErrorInFunction(c) << "frequency " << f_ << " must be > 0"
            << exit(FatalIOError);
    }
}

namespace
{
    Foam::scalar rampFactor(Foam::scalar tau, Foam::scalar f, Foam::scalar n)
    {
        if (n <= 0) return 1;
        return Foam::min(1.0, tau*f/n);
    }
}

Foam::vector Foam::frameAcceleration::acceleration(const scalar t) const
{
    if (type_ == "none" || t < t0_) return Zero;
    const scalar w = twoPi*f_;
    const scalar tau = t - t0_;
    return -A_*rampFactor(tau, f_, ramp_)*w*w*Foam::sin(w*tau + phi_)*e_;
}

Foam::vector Foam::frameAcceleration::displacement(const scalar t) const
{
    if (type_ == "none" || t < t0_) return Zero;
    const scalar w = twoPi*f_;
    const scalar tau = t - t0_;
    return A_*rampFactor(tau, f_, ramp_)*Foam::sin(w*tau + phi_)*e_;
}

Foam::scalar Foam::frameAcceleration::period() const
{
    return (type_ == "none") ? 0 : 1/f_;
}

const char* Foam::frameAcceleration::implementation()
{
    return "local sinusoidal evaluation (libvibroBedFrameMotion not built)";
}

#endif

// ************************************************************************* //
