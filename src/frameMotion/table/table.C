/*---------------------------------------------------------------------------*\
    vibroBed: container motion from a measured shaker signal
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "table.H"
#include "IFstream.H"
#include "IStringStream.H"
#include "DynamicList.H"
#include <cmath>
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace frameMotionModels
{
    defineTypeNameAndDebug(table, 0);
    addToRunTimeSelectionTable(frameMotionModel, table, dictionary);
}
}


namespace
{

// Derivative at xe of the quadratic through (a,fa), (b,fb), (c,fc)
Foam::scalar quadSlope
(
    const Foam::scalar xe,
    const Foam::scalar a, const Foam::scalar fa,
    const Foam::scalar b, const Foam::scalar fb,
    const Foam::scalar c, const Foam::scalar fc
)
{
    return
        fa*((xe - b) + (xe - c))/((a - b)*(a - c))
      + fb*((xe - a) + (xe - c))/((b - a)*(b - c))
      + fc*((xe - a) + (xe - b))/((c - a)*(c - b));
}

// Nodal derivative of samples f at the times t
Foam::scalarField nodalSlope
(
    const Foam::scalarField& t,
    const Foam::scalarField& f
)
{
    const Foam::label n = t.size();
    Foam::scalarField d(n, 0);
    if (n == 2)
    {
        d = (f[1] - f[0])/(t[1] - t[0]);
        return d;
    }
    for (Foam::label i = 0; i < n; ++i)
    {
        const Foam::label j = Foam::min(Foam::max(i - 1, 0), n - 3);
        d[i] = quadSlope
        (
            t[i], t[j], f[j], t[j+1], f[j+1], t[j+2], f[j+2]
        );
    }
    return d;
}

} // End anonymous namespace


void Foam::frameMotionModels::table::readFile(const scalar scale)
{
    IFstream is(file_);
    if (!is.good())
    {
        FatalIOErrorInFunction(coeffs_)
            << "Cannot open entry file " << file_ << exit(FatalIOError);
    }

    DynamicList<scalar> ts, vs;
    string line;
    label lineNo = 0;
    while (is.getLine(line))
    {
        ++lineNo;
        const auto first = line.find_first_not_of(" \t\r");
        if (first == string::npos || line[first] == '#')
        {
            continue;
        }
        IStringStream ls(line);
        scalar tt, vv;
        ls >> tt >> vv;
        if (ls.bad())
        {
            FatalIOErrorInFunction(coeffs_)
                << "Cannot read 't value' on line " << lineNo
                << " of " << file_ << exit(FatalIOError);
        }
        if (ts.size() && tt <= ts.last())
        {
            FatalIOErrorInFunction(coeffs_)
                << "Times not strictly increasing on line " << lineNo
                << " of " << file_ << exit(FatalIOError);
        }
        ts.append(tt);
        vs.append(scale*vv);
    }

    if (ts.size() < 2)
    {
        FatalIOErrorInFunction(coeffs_)
            << "File " << file_ << " holds fewer than 2 samples"
            << exit(FatalIOError);
    }

    t_.transfer(ts);
    scalarField vals;
    vals.transfer(vs);

    const label n = t_.size();

    if (quantity_ == "displacement")
    {
        x_ = vals;
        v_ = nodalSlope(t_, x_);
        a_ = nodalSlope(t_, v_);
    }
    else
    {
        a_ = vals;
        v_.setSize(n);
        x_.setSize(n);
        v_[0] = coeffs_.getOrDefault<scalar>("initialVelocity", 0);
        x_[0] = 0;
        for (label i = 0; i < n - 1; ++i)
        {
            const scalar h = t_[i+1] - t_[i];
            v_[i+1] = v_[i] + 0.5*h*(a_[i] + a_[i+1]);
            x_[i+1] = x_[i] + v_[i]*h + h*h*(2*a_[i] + a_[i+1])/6;
        }
    }
}


Foam::frameMotionModels::table::table
(
    const dictionary& dict,
    const Time& runTime
)
:
    frameMotionModel(typeName, dict, runTime),
    quantity_(coeffs_.get<word>("quantity")),
    file_(coeffs_.get<fileName>("file")),
    outOfBounds_(coeffs_.getOrDefault<word>("outOfBounds", "clamp"))
{
    if (quantity_ != "displacement" && quantity_ != "acceleration")
    {
        FatalIOErrorInFunction(coeffs_)
            << "Entry quantity must be displacement or acceleration, got "
            << quantity_ << exit(FatalIOError);
    }
    if
    (
        outOfBounds_ != "clamp" && outOfBounds_ != "repeat"
     && outOfBounds_ != "error"
    )
    {
        FatalIOErrorInFunction(coeffs_)
            << "Entry outOfBounds must be clamp, repeat or error, got "
            << outOfBounds_ << exit(FatalIOError);
    }

    file_.expand();
    readDirection();
    readFile(coeffs_.getOrDefault<scalar>("scale", 1));

    Info<< "    " << t_.size() << " samples of " << quantity_ << " from "
        << file_ << " over [" << t_.first() << ", " << t_.last()
        << "] s, direction " << direction_ << ", outOfBounds "
        << outOfBounds_ << endl;
}


Foam::label Foam::frameMotionModels::table::locate
(
    const scalar tIn,
    scalar& s,
    label& end
) const
{
    const label n = t_.size();
    scalar t = tIn;
    end = 0;

    if (t < t_.first() || t > t_.last())
    {
        if (outOfBounds_ == "repeat")
        {
            const scalar span = t_.last() - t_.first();
            const scalar tau = t - t_.first();
            t = t_.first() + tau - span*std::floor(tau/span);
        }
        else if (outOfBounds_ == "error")
        {
            FatalErrorInFunction
                << "Time " << tIn << " outside the table [" << t_.first()
                << ", " << t_.last() << "] of " << file_
                << exit(FatalError);
        }
        else
        {
            end = (t < t_.first()) ? -1 : 1;
            s = 0;
            return (end < 0) ? 0 : n - 1;
        }
    }

    // Bisection for the interval i with t_i <= t < t_{i+1}
    label lo = 0, hi = n - 1;
    while (hi - lo > 1)
    {
        const label mid = (lo + hi)/2;
        if (t_[mid] <= t)
        {
            lo = mid;
        }
        else
        {
            hi = mid;
        }
    }
    s = t - t_[lo];
    return lo;
}


Foam::scalar Foam::frameMotionModels::table::evaluate
(
    const scalar t,
    const label what
) const
{
    scalar s;
    label end;
    const label i = locate(t, s, end);

    if (end != 0)
    {
        return (what == 0) ? x_[i] : (what == 1) ? v_[i] : a_[i];
    }

    const scalar h = t_[i+1] - t_[i];
    const scalar w = s/h;

    if (quantity_ == "displacement")
    {
        const scalarField& f = (what == 0) ? x_ : (what == 1) ? v_ : a_;
        return (1 - w)*f[i] + w*f[i+1];
    }

    // acceleration table: exact integrals of the linear a
    const scalar da = (a_[i+1] - a_[i])/h;
    if (what == 2)
    {
        return a_[i] + da*s;
    }
    if (what == 1)
    {
        return v_[i] + a_[i]*s + 0.5*da*s*s;
    }
    return x_[i] + v_[i]*s + 0.5*a_[i]*s*s + da*s*s*s/6;
}


Foam::scalar Foam::frameMotionModels::table::period() const
{
    return (outOfBounds_ == "repeat") ? t_.last() - t_.first() : 0;
}
