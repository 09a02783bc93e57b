/*---------------------------------------------------------------------------*\
    vibroBed: Schaeffer frictional-stress model switching on at alphaMax.
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "SchaefferAlphaMaxFrictionalStress.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{
    defineTypeNameAndDebug(SchaefferAlphaMax, 0);
    addToRunTimeSelectionTable
    (
        frictionalStressModel,
        SchaefferAlphaMax,
        dictionary
    );
}
}
}


void Foam::kineticTheoryModels::frictionalStressModels::SchaefferAlphaMax::
readCoeffs()
{
    coeff_ = dimensionedScalar
    (
        "coeff",
        dimPressure,
        readChecked(coeffDict_, "coeff", 0, VGREAT, false, 1e24)
    );
    exponent_ = readChecked(coeffDict_, "exponent", 0, VGREAT, false, 10);
}


Foam::kineticTheoryModels::frictionalStressModels::SchaefferAlphaMax::
SchaefferAlphaMax
(
    const dictionary& dict
)
:
    vibroBedFrictionalStress(dict, typeName, false),
    coeff_("coeff", dimPressure, 1e24),
    exponent_(10)
{
    readCoeffs();
    checkDictAlphaLimits();
}


void Foam::kineticTheoryModels::frictionalStressModels::SchaefferAlphaMax::
criticalPressure
(
    const state& s,
    const scalar alphaMinFriction,
    const scalar alphaMax,
    scalar& Pc,
    scalar& PcPrime
) const
{
    Pc = 0;
    PcPrime = 0;

    if (s.alpha > alphaMax)
    {
        const scalar excess = s.alpha - alphaMax;
        Pc = coeff_.value()*pow(excess, exponent_);
        PcPrime = coeff_.value()*exponent_*pow(excess, exponent_ - 1);
    }
}


bool Foam::kineticTheoryModels::frictionalStressModels::SchaefferAlphaMax::
read()
{
    vibroBedFrictionalStress::read();
    readCoeffs();
    checkDictAlphaLimits();
    return true;
}
