/*---------------------------------------------------------------------------*\
    vibroBed: Beetstra-van der Hoef-Kuipers drag law of the CFD-DEM coupling
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "Beetstra.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace cfdDem
{
namespace dragModels
{
    defineTypeNameAndDebug(Beetstra, 0);
    addToRunTimeSelectionTable(dragModel, Beetstra, dictionary);
}
}
}


Foam::cfdDem::dragModels::Beetstra::Beetstra
(
    const dictionary& dict
)
:
    dragModel(dict)
{}


Foam::scalar Foam::cfdDem::dragModels::Beetstra::coeff
(
    const scalar eps,
    const scalar d,
    const scalar magUr,
    const scalar rho,
    const scalar mu
) const
{
    using constant::mathematical::pi;
    const scalar phi = 1 - eps;
    const scalar Re = max(eps*rho*magUr*d/mu, 1e-12);
    const scalar F =
        10*phi/sqr(eps) + sqr(eps)*(1 + 1.5*Foam::sqrt(phi))
      + 0.413*Re/(24*sqr(eps))
       *(1/eps + 3*phi*eps + 8.4*Foam::pow(Re, -0.343))
       /(1 + Foam::pow(10.0, 3*phi)*Foam::pow(Re, -0.5*(1 + 4*phi)));
    return 3*pi*mu*d*eps*F;
}


// ************************************************************************* //
