/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - frame motion, time-step and
    scene options read at start-up
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

autoPtr<frameMotionModel> frameMotionPtr(frameMotionModel::New(runTime));
const frameMotionModel& frame = frameMotionPtr();

// Writable access to the registered g: readGravitationalAcceleration.H hands
// out a const reference to the gravity MeshObject held (non-const, on the
// heap) by the Time registry; phase pairs and prghPressure use this object
uniformDimensionedVectorField& gRef = const_cast<meshObjects::gravity&>(g);

// Gravity of the laboratory frame, as read from constant/g
const dimensionedVector gLab("gLab", g.dimensions(), g.value());

// Unit vector along the gravity axis (sign-free), used for the reference
// height hRef: ghRef = g_eff & axis*hRef
const vector gAxis
(
    mag(gLab.value()) > SMALL
  ? vector(cmptMag(gLab.value())/mag(gLab.value()))
  : vector::zero
);

// Time-step limit: at least minStepsPerPeriod steps per frame period
const scalar minStepsPerPeriod
(
    runTime.controlDict().getOrDefault<scalar>("minStepsPerPeriod", 0)
);
if (minStepsPerPeriod < 0)
{
    FatalIOErrorInFunction(runTime.controlDict())
        << "Entry minStepsPerPeriod must be >= 0, got " << minStepsPerPeriod
        << exit(FatalIOError);
}
const scalar periodDeltaT
(
    (minStepsPerPeriod > 0 && frame.period() > 0)
  ? frame.period()/minStepsPerPeriod
  : GREAT
);
if (periodDeltaT < GREAT)
{
    Info<< "Time step limited to period/minStepsPerPeriod = "
        << periodDeltaT << " s" << endl;
}

// Scene options (PIMPLE dictionary)
const bool solveEnergy
(
    pimple.dict().getOrDefault<bool>("solveEnergy", true)
);

const word frictionalPressureGradient
(
    pimple.dict().getOrDefault<word>("frictionalPressureGradient", "implicit")
);
if
(
    frictionalPressureGradient != "implicit"
 && frictionalPressureGradient != "explicit"
)
{
    FatalIOErrorInFunction(pimple.dict())
        << "Entry frictionalPressureGradient must be implicit or explicit, got "
        << frictionalPressureGradient << exit(FatalIOError);
}

#include "createFrictionalPressureGradient.H"

Info<< "Energy equations: " << (solveEnergy ? "solved" : "skipped (isothermal)")
    << endl;

// Frame-motion time series (libvibroBedFrameMotion, shared with
// vibratedCfdDemFoam): postProcessing/frameMotion/<startTime>/frameMotion.dat
frameMotionLog frameLog(runTime, frame);
