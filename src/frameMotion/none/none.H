/*---------------------------------------------------------------------------*\
    vibroBed: frame at rest
    License: GPL-3.0-or-later

Class
    Foam::frameMotionModels::none

Description
    The container does not move: zero displacement, velocity and
    acceleration, so g_eff = g.

Usage
    constant/frameMotionProperties:
    \verbatim
    frameMotion     none;
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_frameMotionModels_none_H
#define vibroBed_frameMotionModels_none_H

#include "frameMotionModel.H"

namespace Foam
{
namespace frameMotionModels
{

class none
:
    public frameMotionModel
{
public:

    TypeName("none");

    none(const dictionary& dict, const Time& runTime);

    virtual ~none() = default;

    virtual vector displacement(const scalar) const
    {
        return Zero;
    }

    virtual vector velocity(const scalar) const
    {
        return Zero;
    }

    virtual vector acceleration(const scalar) const
    {
        return Zero;
    }

    virtual bool active() const
    {
        return false;
    }
};

} // End namespace frameMotionModels
} // End namespace Foam

#endif
