/*---------------------------------------------------------------------------*\
    vibroBed: Di Felice drag law of the CFD-DEM coupling
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "DiFelice.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace cfdDem
{
namespace dragModels
{
    defineTypeNameAndDebug(DiFelice, 0);
    addToRunTimeSelectionTable(dragModel, DiFelice, dictionary);
}
}
}


Foam::cfdDem::dragModels::DiFelice::DiFelice
(
    const dictionary& dict
)
:
    dragModel(dict)
{}


Foam::scalar Foam::cfdDem::dragModels::DiFelice::coeff
(
    const scalar eps,
    const scalar d,
    const scalar magUr,
    const scalar rho,
    const scalar mu
) const
{
    using constant::mathematical::pi;
    const scalar Re = max(eps*rho*magUr*d/mu, 1e-12);
    const scalar chi =
        3.7 - 0.65*Foam::exp(-0.5*sqr(1.5 - Foam::log10(Re)));
    // Cd |Ur| = (0.63 sqrt(|Ur|) + 4.8 sqrt(mu/(eps rho d)))^2, finite at 0
    const scalar CdUr =
        sqr(0.63*Foam::sqrt(magUr) + 4.8*Foam::sqrt(mu/(eps*rho*d)));
    return 0.5*CdUr*rho*pi*d*d/4*Foam::pow(eps, 2 - chi);
}


// ************************************************************************* //
