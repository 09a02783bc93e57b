/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     Beetstra.H
    Purpose:  Beetstra, van der Hoef and Kuipers (2007) drag from lattice-Boltzmann data.
    License:  GPL-3.0-or-later

Description
    Beetstra et al. (2007), AIChE J. 53, 489, monodisperse form with
    phi = 1 - eps:
      F = 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi))
        + 0.413 Re/(24 eps^2) [1/eps + 3 phi eps + 8.4 Re^-0.343]
                             / [1 + 10^(3 phi) Re^(-(1 + 4 phi)/2)],
    C = 3 pi mu d eps F (F normalised by the Stokes drag on the superficial
    slip eps |Ur|).

Usage
    In constant/couplingProperties:
    \verbatim
    dragModel   Beetstra;
    \endverbatim
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_dragModels_Beetstra_H
#define vibroBed_dragModels_Beetstra_H

#include "dragModel.H"

namespace Foam
{
namespace dragModels
{

class Beetstra
:
    public dragModel
{
public:

    TypeName("Beetstra");

    explicit Beetstra(const dictionary& dict);

    virtual ~Beetstra() = default;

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
