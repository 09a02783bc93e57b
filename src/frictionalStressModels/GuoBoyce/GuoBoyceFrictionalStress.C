/*---------------------------------------------------------------------------*\
    vibroBed: Guo-Boyce frictional-stress model.
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "GuoBoyceFrictionalStress.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{
    defineTypeNameAndDebug(GuoBoyce, 0);
    addToRunTimeSelectionTable(frictionalStressModel, GuoBoyce, dictionary);
}
}
}


void Foam::kineticTheoryModels::frictionalStressModels::GuoBoyce::readCoeffs()
{
    delta_ = readChecked(coeffDict_, "delta", 0, 1, false, 0.01);
    transitionSlope_ =
        readChecked(coeffDict_, "transitionSlope", 0, VGREAT, false, 1e4);
    schaefferCoeff_ = dimensionedScalar
    (
        "schaefferCoeff",
        dimPressure,
        readChecked(coeffDict_, "schaefferCoeff", 0, VGREAT, false, 1e24)
    );
    schaefferExponent_ =
        readChecked(coeffDict_, "schaefferExponent", 0, VGREAT, false, 10);
}


Foam::kineticTheoryModels::frictionalStressModels::GuoBoyce::GuoBoyce
(
    const dictionary& dict
)
:
    vibroBedFrictionalStress(dict, typeName, true),
    delta_(0.01),
    transitionSlope_(1e4),
    schaefferCoeff_("schaefferCoeff", dimPressure, 1e24),
    schaefferExponent_(10)
{
    readCoeffs();
    checkDictAlphaLimits();
}


void Foam::kineticTheoryModels::frictionalStressModels::GuoBoyce::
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

    if (s.alpha <= alphaMinFriction)
    {
        return;
    }

    const scalar K =
        s.rho*sqr((alphaMax - alphaMinFriction)*s.gammaDot*s.d);

    if (s.alpha <= alphaMax - delta_)
    {
        const scalar gap = alphaMax - s.alpha;
        const scalar a = transitionSlope_*(s.alpha - alphaMinFriction);
        const scalar twoByPi = 2/constant::mathematical::pi;
        const scalar nt = twoByPi*atan(a);

        Pc = K*nt/sqr(gap);
        PcPrime =
            K
           *(
                twoByPi*transitionSlope_/(1 + sqr(a))/sqr(gap)
              + 2*nt/pow3(gap)
            );
    }
    else
    {
        const scalar excess = s.alpha - alphaMax + delta_;
        const scalar C = schaefferCoeff_.value();
        const scalar m = schaefferExponent_;

        Pc = K/sqr(delta_) + C*pow(excess, m);
        PcPrime = C*m*pow(excess, m - 1);
    }
}


bool Foam::kineticTheoryModels::frictionalStressModels::GuoBoyce::read()
{
    vibroBedFrictionalStress::read();
    readCoeffs();
    checkDictAlphaLimits();
    return true;
}
