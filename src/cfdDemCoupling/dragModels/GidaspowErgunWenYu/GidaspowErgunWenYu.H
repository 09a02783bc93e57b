/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     GidaspowErgunWenYu.H
    Purpose:  Gidaspow drag: Ergun below eps = 0.8, Wen-Yu above.
    License:  GPL-3.0-or-later

Description
    Gidaspow (1994):
      eps < 0.8:  beta = 150 (1-eps)^2 mu/(eps d^2) + 1.75 (1-eps) rho |Ur|/d
      eps >= 0.8: beta = 3/4 Cd eps (1-eps) rho |Ur| / d eps^-2.65,
                  Cd = 24/Re (1 + 0.15 Re^0.687) (Re < 1000), 0.44 above,
    and C = beta V_p/(1-eps).

Usage
    In constant/couplingProperties:
    \verbatim
    dragModel   GidaspowErgunWenYu;
    \endverbatim
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_dragModels_GidaspowErgunWenYu_H
#define vibroBed_dragModels_GidaspowErgunWenYu_H

#include "dragModel.H"

namespace Foam
{
namespace dragModels
{

class GidaspowErgunWenYu
:
    public dragModel
{
public:

    TypeName("GidaspowErgunWenYu");

    explicit GidaspowErgunWenYu(const dictionary& dict);

    virtual ~GidaspowErgunWenYu() = default;

    virtual scalar coeff
    (
        const scalar eps,
        const scalar d,
        const scalar magUr,
        const scalar rho,
        const scalar mu
    ) const;
};

} // End namespace dragModels
} // End namespace Foam

#endif
