/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     DiFelice.H
    Purpose:  Di Felice (1994) drag with the voidage function eps^-chi.
    License:  GPL-3.0-or-later

Description
    Di Felice (1994), Int. J. Multiphase Flow 20, 153:
      F = 1/2 Cd rho (pi d^2/4) eps^2 |Ur| Ur eps^-chi,
      Cd = (0.63 + 4.8/sqrt(Re))^2,
      chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2/2),
    so C = 1/2 Cd rho (pi d^2/4) eps^(2-chi) |Ur|.

Usage
    In constant/couplingProperties:
    \verbatim
    dragModel   DiFelice;
    \endverbatim
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_dragModels_DiFelice_H
#define vibroBed_dragModels_DiFelice_H

#include "dragModel.H"

namespace Foam
{
namespace dragModels
{

class DiFelice
:
    public dragModel
{
public:

    TypeName("DiFelice");

    explicit DiFelice(const dictionary& dict);

    virtual ~DiFelice() = default;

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
