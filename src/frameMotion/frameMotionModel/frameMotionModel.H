/*---------------------------------------------------------------------------*\
    vibroBed: base class of the container-frame motion models
    License: GPL-3.0-or-later

Class
    Foam::frameMotionModel

Description
    Prescribed rigid translation of the container (the "frame") along a
    fixed direction e_v.  A model gives the frame displacement x(t), velocity
    v(t) and acceleration a(t); a solver written in the container frame feels
    the effective gravity

        g_eff(t) = g - a(t)

    The model is selected in constant/frameMotionProperties; a missing file
    selects "none".

Usage
    constant/frameMotionProperties:
    \verbatim
    frameMotion     sinusoidal;         // none | sinusoidal | table
    sinusoidalCoeffs
    {
        amplitude   4.5e-3;             // [m]
        frequency   5;                  // [Hz]
        phase       0;                  // [rad]
        direction   (0 1 0);            // optional; default -g/|g|
        startTime   0;                  // optional [s]
        rampPeriods 0;                  // optional
    }
    \endverbatim

SourceFiles
    frameMotionModel.C
    frameMotionModelNew.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_frameMotionModel_H
#define vibroBed_frameMotionModel_H

#include "Time.H"
#include "dictionary.H"
#include "autoPtr.H"
#include "runTimeSelectionTables.H"

namespace Foam
{

class frameMotionModel
{
protected:

    //- The Time the model belongs to
    const Time& runTime_;

    //- The model's coefficient dictionary (<type>Coeffs), empty for none
    dictionary coeffs_;

    //- Unit vibration direction
    vector direction_;

    //- Read the direction (entry "direction", else -g/|g| from constant/g)
    void readDirection();

public:

    TypeName("frameMotionModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        frameMotionModel,
        dictionary,
        (const dictionary& dict, const Time& runTime),
        (dict, runTime)
    );

    // Constructors

        //- Construct from the frameMotionProperties dictionary
        frameMotionModel
        (
            const word& type,
            const dictionary& dict,
            const Time& runTime
        );

        //- No copy
        frameMotionModel(const frameMotionModel&) = delete;
        void operator=(const frameMotionModel&) = delete;

    // Selectors

        //- Read constant/frameMotionProperties; a missing file selects none
        static autoPtr<frameMotionModel> New(const Time& runTime);

        //- Select from a given frameMotionProperties-like dictionary
        static autoPtr<frameMotionModel> New
        (
            const dictionary& dict,
            const Time& runTime
        );

    //- Destructor
    virtual ~frameMotionModel() = default;

    // Member functions

        //- Unit vibration direction
        const vector& direction() const
        {
            return direction_;
        }

        //- Frame displacement [m]
        virtual vector displacement(const scalar t) const = 0;

        //- Frame velocity [m/s]
        virtual vector velocity(const scalar t) const = 0;

        //- Frame acceleration [m/s^2]
        virtual vector acceleration(const scalar t) const = 0;

        //- Period [s], 0 if the motion is not periodic
        virtual scalar period() const;

        //- Whether the frame moves at all
        virtual bool active() const
        {
            return true;
        }

        //- Effective gravity in the container frame: g - a(t)
        vector gEffective(const vector& g, const scalar t) const
        {
            return g - acceleration(t);
        }
};

} // End namespace Foam

// The solvers that select a frame motion also log it
#include "frameMotionLog.H"

#endif
