/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - values the stability checks report
    (checkAlphaBounds.H, issue 9)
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
