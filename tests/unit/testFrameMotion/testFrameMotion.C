/*---------------------------------------------------------------------------*\
    vibroBed: unit test of libvibroBedFrameMotion (none, sinusoidal, table)
    License: GPL-3.0-or-later

Application
    testFrameMotion

Description
    Asserts the frame displacement, velocity and acceleration of the models
    against analytic values, the table interpolation/integration against
    polynomials it must reproduce exactly, and the rejection of bad input.
    Writes its table files into the current directory.  Exit code = number
    of failed checks.

Usage
    testFrameMotion
\*---------------------------------------------------------------------------*/

#include "argList.H"
#include "Time.H"
#include "OFstream.H"
#include "IStringStream.H"
#include "mathematicalConstants.H"
#include "frameMotionModel.H"
#include "error.H"
#include <cmath>

using namespace Foam;

static label nFail = 0;
static label nPass = 0;

static void check
(
    const bool ok,
    const std::string& what,
    const scalar got,
    const scalar want
)
{
    if (ok)
    {
        ++nPass;
    }
    else
    {
        ++nFail;
        Info<< "FAIL: " << what.c_str() << " got " << got << " want " << want
            << endl;
    }
}

static void close
(
    const std::string& what,
    const scalar got,
    const scalar want,
    const scalar tol
)
{
    check(mag(got - want) <= tol*max(mag(want), 1.0), what, got, want);
}

static autoPtr<frameMotionModel> make(const Time& rt, const string& text)
{
    IStringStream is(text);
    dictionary dict(is);
    return frameMotionModel::New(dict, rt);
}

int main(int argc, char *argv[])
{
    argList::noParallel();
    argList::noBanner();
    argList args(argc, argv, false, false, false);

    dictionary controlDict;
    controlDict.add("deltaT", 1.0);
    controlDict.add("writeFrequency", 1.0);
    Time runTime(controlDict, cwd(), ".", "system", "constant", false);

    const scalar pi = constant::mathematical::pi;
    const vector up(0, 1, 0);

    // ---- none
    {
        autoPtr<frameMotionModel> m = make(runTime, "frameMotion none;");
        check(!m->active(), "none inactive", 0, 0);
        close("none |x|", mag(m->displacement(0.3)), 0, 1e-15);
        close("none |a|", mag(m->acceleration(0.3)), 0, 1e-15);
        const vector g(0, -9.81, 0);
        close("none gEff", m->gEffective(g, 0.7).y(), -9.81, 1e-15);
        close("none period", m->period(), 0, 1e-15);
    }

    // ---- sinusoidal, no ramp
    {
        const scalar A = 4.5e-3, f = 5, phi = 0.3, w = 2*pi*f;
        autoPtr<frameMotionModel> m = make
        (
            runTime,
            "frameMotion sinusoidal; sinusoidalCoeffs { amplitude 4.5e-3;"
            " frequency 5; phase 0.3; direction (0 2 0); }"
        );
        close("sin period", m->period(), 0.2, 1e-14);
        close("sin direction", m->direction().y(), 1, 1e-14);
        for (const scalar t : {0.0, 0.013, 0.05, 0.1234, 0.77})
        {
            close("sin x", m->displacement(t) & up, A*std::sin(w*t + phi), 1e-12);
            close("sin v", m->velocity(t) & up, A*w*std::cos(w*t + phi), 1e-12);
            close
            (
                "sin a", m->acceleration(t) & up, -A*w*w*std::sin(w*t + phi), 1e-12
            );
            close("sin a off-axis", m->acceleration(t).x(), 0, 1e-15);
        }
        // Gamma = A w^2/g = 0.4527 at the paper's operating point; at the
        // displacement maximum a = -A w^2 e_v, so |g_eff| = g (1 - Gamma)
        const vector g(0, -9.81, 0);
        const scalar tTop = (pi/2 - phi)/w;
        close
        (
            "sin gEff at top", m->gEffective(g, tTop).y(),
            -9.81 + A*w*w, 1e-12
        );
    }

    // ---- sinusoidal with start time and ramp: derivatives consistent
    {
        autoPtr<frameMotionModel> m = make
        (
            runTime,
            "frameMotion sinusoidal; sinusoidalCoeffs { amplitude 2e-3;"
            " frequency 10; direction (0 1 0); startTime 0.1;"
            " rampPeriods 2; }"
        );
        close("ramp x before start", mag(m->displacement(0.05)), 0, 1e-15);
        close("ramp a before start", mag(m->acceleration(0.05)), 0, 1e-15);
        const scalar h = 1e-6;
        for (const scalar t : {0.1123, 0.15, 0.2777, 0.35})
        {
            const scalar vFd =
                ((m->displacement(t + h) - m->displacement(t - h)) & up)/(2*h);
            const scalar aFd =
                ((m->velocity(t + h) - m->velocity(t - h)) & up)/(2*h);
            close("ramp v = dx/dt", m->velocity(t) & up, vFd, 1e-6);
            close("ramp a = dv/dt", m->acceleration(t) & up, aFd, 1e-5);
        }
        // after the ramp (t >= 0.3) full amplitude
        const scalar w = 2*pi*10, t = 0.3375;
        close("ramp full amplitude", m->displacement(t) & up,
            2e-3*std::sin(w*(t - 0.1)), 1e-12);
    }

    // ---- table of displacement: x = c t^2 on uneven samples
    {
        const scalar c = 0.7;
        const scalarList ts({0, 0.1, 0.25, 0.3, 0.5, 0.65, 0.9, 1.0});
        {
            OFstream os("testFrameMotion_disp.dat");
            os  << "# t x" << nl << nl;
            for (const scalar t : ts)
            {
                os  << t << ' ' << c*t*t << nl;
            }
        }
        autoPtr<frameMotionModel> m = make
        (
            runTime,
            "frameMotion table; tableCoeffs { quantity displacement;"
            " file \"testFrameMotion_disp.dat\"; direction (0 0 1); }"
        );
        const vector ez(0, 0, 1);
        for (const scalar t : ts)
        {
            close("tab-x x at sample", m->displacement(t) & ez, c*t*t, 1e-12);
            close("tab-x v at sample", m->velocity(t) & ez, 2*c*t, 1e-10);
            close("tab-x a at sample", m->acceleration(t) & ez, 2*c, 1e-8);
        }
        // linear interpolation of x between samples, exact v (linear in t)
        const scalar t = 0.4;
        close("tab-x x interpolated", m->displacement(t) & ez,
            0.5*(c*0.3*0.3 + c*0.5*0.5), 1e-12);
        close("tab-x v interpolated", m->velocity(t) & ez, 2*c*t, 1e-10);
        // clamp outside
        close("tab-x clamp", m->displacement(2.0) & ez, c, 1e-12);
        close("tab-x period", m->period(), 0, 1e-15);
    }

    // ---- table of acceleration: a = a0 + b t, integrated exactly
    {
        const scalar a0 = 3, b = -4;
        const scalarList ts({0, 0.05, 0.2, 0.35, 0.4, 0.6, 0.8});
        {
            OFstream os("testFrameMotion_acc.dat");
            for (const scalar t : ts)
            {
                os  << t << '\t' << (a0 + b*t)/1000 << nl;
            }
        }
        autoPtr<frameMotionModel> m = make
        (
            runTime,
            "frameMotion table; tableCoeffs { quantity acceleration;"
            " file \"testFrameMotion_acc.dat\"; direction (0 1 0);"
            " scale 1000; initialVelocity 0.5; outOfBounds repeat; }"
        );
        for (const scalar t : {0.0, 0.03, 0.2, 0.37, 0.55, 0.8})
        {
            close("tab-a a", m->acceleration(t) & up, a0 + b*t, 1e-12);
            close("tab-a v", m->velocity(t) & up, 0.5 + a0*t + b*t*t/2, 1e-12);
            close
            (
                "tab-a x", m->displacement(t) & up,
                0.5*t + a0*t*t/2 + b*t*t*t/6, 1e-12
            );
        }
        close("tab-a period (repeat)", m->period(), 0.8, 1e-14);
        close("tab-a repeat", m->acceleration(0.8 + 0.37) & up,
            a0 + b*0.37, 1e-10);
    }

    // ---- bad input is rejected with a FatalIOError
    FatalIOError.throwExceptions();
    FatalError.throwExceptions();
    for
    (
        const char* bad :
        {
            "frameMotion sinusoidal; sinusoidalCoeffs { amplitude -1;"
            " frequency 5; direction (0 1 0); }",
            "frameMotion sinusoidal; sinusoidalCoeffs { amplitude 1e-3;"
            " frequency 0; direction (0 1 0); }",
            "frameMotion sinusoidal; sinusoidalCoeffs { amplitude 1e-3;"
            " frequency 5; direction (0 0 0); }",
            "frameMotion table; tableCoeffs { quantity jerk;"
            " file \"testFrameMotion_acc.dat\"; direction (0 1 0); }",
            "frameMotion wobble;"
        }
    )
    {
        bool thrown = false;
        try
        {
            make(runTime, bad);
        }
        catch (const Foam::error&)
        {
            thrown = true;
        }
        check(thrown, std::string("rejects: ") + bad, 0, 1);
    }

    Info<< nl << "testFrameMotion: " << nPass << " passed, " << nFail
        << " failed" << endl;

    return nFail;
}
