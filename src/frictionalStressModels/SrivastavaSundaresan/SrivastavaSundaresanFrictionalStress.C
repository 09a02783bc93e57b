/*---------------------------------------------------------------------------*\
    vibroBed: Srivastava-Sundaresan frictional-stress model.
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "SrivastavaSundaresanFrictionalStress.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{
    defineTypeNameAndDebug(SrivastavaSundaresan, 0);
    addToRunTimeSelectionTable
    (
        frictionalStressModel,
        SrivastavaSundaresan,
        dictionary
    );
}
}
}


void Foam::kineticTheoryModels::frictionalStressModels::SrivastavaSundaresan::
readCoeffs()
{
    Fr_ = dimensionedScalar
    (
        "Fr",
        dimPressure,
        readChecked(coeffDict_, "Fr", 0, VGREAT, true, 0)
    );
    r_ = readChecked(coeffDict_, "r", 0, VGREAT, true, 0);
    s_ = readChecked(coeffDict_, "s", 0, VGREAT, true, 0);
    delta_ = readChecked(coeffDict_, "delta", 0, 1, false, 0.01);
}


Foam::kineticTheoryModels::frictionalStressModels::SrivastavaSundaresan::
SrivastavaSundaresan
(
    const dictionary& dict
)
:
    vibroBedFrictionalStress(dict, typeName, true),
    Fr_("Fr", dimPressure, 0.05),
    r_(2),
    s_(5),
    delta_(0.01)
{
    readCoeffs();
    checkDictAlphaLimits();
}


void Foam::kineticTheoryModels::frictionalStressModels::SrivastavaSundaresan::
powerLaw
(
    const scalar alpha,
    const scalar alphaMinFriction,
    const scalar alphaMax,
    scalar& Pc,
    scalar& PcPrime
) const
{
    const scalar excess = alpha - alphaMinFriction;
    const scalar gap = alphaMax - alpha;
    const scalar Fr = Fr_.value();

    Pc = Fr*pow(excess, r_)/pow(gap, s_);
    PcPrime =
        Fr
       *(
            r_*pow(excess, r_ - 1)/pow(gap, s_)
          + s_*pow(excess, r_)/pow(gap, s_ + 1)
        );
}


void Foam::kineticTheoryModels::frictionalStressModels::SrivastavaSundaresan::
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

    const scalar alphaSwitch = alphaMax - delta_;

    if (s.alpha <= alphaSwitch)
    {
        powerLaw(s.alpha, alphaMinFriction, alphaMax, Pc, PcPrime);
    }
    else
    {
        scalar Pc0 = 0;
        powerLaw(alphaSwitch, alphaMinFriction, alphaMax, Pc0, PcPrime);
        Pc = Pc0 + PcPrime*(s.alpha - alphaSwitch);
    }
}


bool Foam::kineticTheoryModels::frictionalStressModels::SrivastavaSundaresan::
read()
{
    vibroBedFrictionalStress::read();
    readCoeffs();
    checkDictAlphaLimits();
    return true;
}
