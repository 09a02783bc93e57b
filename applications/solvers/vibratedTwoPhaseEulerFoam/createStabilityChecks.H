/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - values the stability checks report
    (checkAlphaBounds.H)
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

const scalar alpha1StartMax(gMax(alpha1.primitiveField()));
if (alpha1StartMax > phase1.alphaMax())
{
    WarningInFunction
        << "Initial " << alpha1.name() << " reaches " << alpha1StartMax
        << ", above alphaMax " << phase1.alphaMax() << " of "
        << phase1.name() << " (constant/phaseProperties)" << endl;
}

// Largest admissible excess of alpha over max(alphaMax, initial packing):
// beyond it the bed is over-compacted far past any packing the frictional
// model can hold, and the drag terms in
// 1/alpha.air are about to overflow (PIMPLE entry alphaMaxExcess, default 0.1)
const scalar alpha1MaxExcess
(
    pimple.dict().getOrDefault<scalar>("alphaMaxExcess", 0.1)
);
if (!(alpha1MaxExcess > 0))
{
    FatalIOErrorInFunction(pimple.dict())
        << "Entry alphaMaxExcess = " << alpha1MaxExcess << " in "
        << pimple.dict().name() << " must be positive" << nl
        << exit(FatalIOError);
}
const scalar alpha1Ceiling
(
    max(phase1.alphaMax(), alpha1StartMax) + alpha1MaxExcess
);
