/*---------------------------------------------------------------------------*\
    vibroBed: container motion from a measured shaker signal
    License: GPL-3.0-or-later

Class
    Foam::frameMotionModels::table

Description
    Frame motion along e_v from a two-column text file "t value" (lines
    starting with # and blank lines are skipped; times strictly increasing).

    quantity displacement:
        x is interpolated linearly between the samples; v and a at the
        samples are the derivatives of the quadratic through each sample and
        its neighbours (exact for x quadratic in t) and are interpolated
        linearly in between.

    quantity acceleration:
        a is interpolated linearly; v and x are its exact integrals
        (piecewise quadratic and cubic) from v(t_0) = initialVelocity and
        x(t_0) = 0.

    Outside the sampled range (outOfBounds):
        clamp  (default) x, v and a keep their end values
        repeat the signal repeats with period t_last - t_first
        error  FatalError

Usage
    \verbatim
    frameMotion     table;
    tableCoeffs
    {
        quantity        displacement;       // displacement | acceleration
        file            "<constant>/shaker.dat";    // columns: t value
        direction       (0 1 0);            // optional, default -g/|g|
        scale           1;                  // optional factor on value
        outOfBounds     clamp;              // optional clamp|repeat|error
        initialVelocity 0;                  // optional, acceleration only
    }
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_frameMotionModels_table_H
#define vibroBed_frameMotionModels_table_H

#include "frameMotionModel.H"
#include "scalarField.H"

namespace Foam
{
namespace frameMotionModels
{

class table
:
    public frameMotionModel
{
    // Data

        word quantity_;
        fileName file_;
        word outOfBounds_;

        //- Sample times
        scalarField t_;

        //- Displacement, velocity, acceleration at the samples
        scalarField x_;
        scalarField v_;
        scalarField a_;

    // Private member functions

        //- Read the two-column file
        void readFile(const scalar scale);

        //- Map t into the table range; returns the interval index and the
        //  offset s = t - t_i (>= 0); flags whether t was clamped at an end
        label locate(const scalar t, scalar& s, label& end) const;

        //- Component along e_v: 0 displacement, 1 velocity, 2 acceleration
        scalar evaluate(const scalar t, const label what) const;

public:

    TypeName("table");

    table(const dictionary& dict, const Time& runTime);

    virtual ~table() = default;

    virtual vector displacement(const scalar t) const
    {
        return evaluate(t, 0)*direction_;
    }

    virtual vector velocity(const scalar t) const
    {
        return evaluate(t, 1)*direction_;
    }

    virtual vector acceleration(const scalar t) const
    {
        return evaluate(t, 2)*direction_;
    }

    //- The table span if outOfBounds is repeat, else 0
    virtual scalar period() const;
};

} // End namespace frameMotionModels
} // End namespace Foam

#endif
