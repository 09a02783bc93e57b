/*---------------------------------------------------------------------------*\
    vibroBed: Gidaspow (Ergun / Wen-Yu) drag law of the CFD-DEM coupling
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "GidaspowErgunWenYu.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace cfdDem
{
namespace dragModels
{
    defineTypeNameAndDebug(GidaspowErgunWenYu, 0);
    addToRunTimeSelectionTable(dragModel, GidaspowErgunWenYu, dictionary);
}
}
}


Foam::cfdDem::dragModels::GidaspowErgunWenYu::GidaspowErgunWenYu
(
    const dictionary& dict
)
:
    dragModel(dict)
{}


Foam::scalar Foam::cfdDem::dragModels::GidaspowErgunWenYu::coeff
(
    const scalar eps,
    const scalar d,
    const scalar magUr,
    const scalar rho,
    const scalar mu
) const
{
    using constant::mathematical::pi;
    const scalar Vp = pi/6*d*d*d;
    if (eps < 0.8)
    {
        // beta/(1-eps), finite as eps -> 1
        return Vp*(150*(1 - eps)*mu/(eps*d*d) + 1.75*rho*magUr/d);
    }
    const scalar Re = max(eps*rho*magUr*d/mu, 1e-12);
    const scalar Cd =
        Re < 1000 ? 24/Re*(1 + 0.15*Foam::pow(Re, 0.687)) : 0.44;
    // Cd*Re is finite as Re -> 0
    const scalar CdUr =
        Re < 1000
      ? 24*mu/(eps*rho*d)*(1 + 0.15*Foam::pow(Re, 0.687))
      : Cd*magUr;
    return Vp*0.75*CdUr*eps*rho/d*Foam::pow(eps, -2.65);
}


// ************************************************************************* //
