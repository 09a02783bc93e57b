/*---------------------------------------------------------------------------*\
    vibroBed: time series of the container-frame motion, written by every
              vibroBed solver
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::frameMotionLog

Description
    The master rank writes

        postProcessing/frameMotion/<startTime>/frameMotion.dat

    with a '#' header (model, direction, period, column names) and one row
    per call of write(t, g):

        t  x_x x_y x_z  v_x v_y v_z  a_x a_y a_z  gEff_x gEff_y gEff_z

    (SI, 10 significant digits, whitespace separated), the frame
    displacement, velocity and acceleration of the frameMotionModel at t and
    g_eff = g - a(t) for the laboratory gravity g.  vibratedTwoPhaseEulerFoam
    and vibratedCfdDemFoam both call write at the new time level of every
    step, so the two solvers give the same file for the same
    frameMotionProperties and time steps.

Usage
    \verbatim
    autoPtr<frameMotionModel> frame(frameMotionModel::New(runTime));
    frameMotionLog frameLog(runTime, frame());   // opens the file
    ...
    ++runTime;
    frameLog.write(runTime.value(), g.value());   // g of the laboratory
    \endverbatim

SourceFiles
    frameMotionLog.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_frameMotionLog_H
#define vibroBed_frameMotionLog_H

#include "OFstream.H"
#include "autoPtr.H"
#include "vector.H"

namespace Foam
{

class Time;
class frameMotionModel;

class frameMotionLog
{
    // Private data

        //- The motion that is logged
        const frameMotionModel& frame_;

        //- The file (master rank only)
        autoPtr<OFstream> osPtr_;


public:

    // Constructors

        //- Open postProcessing/frameMotion/<runTime.timeName()>/
        //  frameMotion.dat on the master and write its header
        frameMotionLog(const Time& runTime, const frameMotionModel& frame);

        //- No copy
        frameMotionLog(const frameMotionLog&) = delete;
        void operator=(const frameMotionLog&) = delete;


    // Member Functions

        //- Append the row of time t; g is the laboratory gravity
        void write(const scalar t, const vector& g);
};

} // End namespace Foam

#endif

// ************************************************************************* //
