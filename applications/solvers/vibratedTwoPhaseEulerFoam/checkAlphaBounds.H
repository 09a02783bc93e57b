/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - stop with the cause when the phase
    fraction solve leaves [0, 1) or produces NaN/Inf, or compacts the bed
    far above alphaMax (createStabilityChecks.H: alpha1Ceiling).
    twoPhaseSystem::solve clips an unbounded implicit solution to [0, 1]; a
    cell at alpha.particles = 1 holds no gas, and the drag model's 1/alpha.air
    terms then end the run with a floating-point exception and no message.
    The usual cause is a solids pressure too stiff for the implicit
    particle-pressure solve, e.g. an initial packing above alphaMax with a
    frictional model whose pressure is not capped there.
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/
{
    scalar aMax = -GREAT;
    scalar aMin = GREAT;
    label nBad = 0;
    label badCell = -1;
    auto visit = [&](const scalarField& values, const bool internal)
    {
        forAll(values, i)
        {
            const scalar a = values[i];
            if (!std::isfinite(a) || a >= 1 || a < -1e-6)
            {
                if (internal && badCell < 0) badCell = i;
                ++nBad;
            }
            if (std::isfinite(a))
            {
                aMax = max(aMax, a);
                aMin = min(aMin, a);
            }
        }
    };
    visit(alpha1.primitiveField(), true);
    forAll(alpha1.boundaryField(), patchi)
    {
        visit(alpha1.boundaryField()[patchi], false);
    }
    reduce(nBad, sumOp<label>());
    reduce(aMax, maxOp<scalar>());
    if (nBad > 0)
    {
        reduce(aMin, minOp<scalar>());
        FatalErrorInFunction
            << alpha1.name()
            << " left [0, 1) after the phase-fraction solve at t = "
            << runTime.timeName() << ": " << nBad
            << " cell(s) with NaN/Inf or a value outside [0, 1) (min " << aMin
            << ", max " << aMax << "; first bad cell " << badCell
            << " on processor " << Pstream::myProcNo() << ")." << nl;

        // In the first steps the cause is the field the run started from;
        // later it is a compaction the time step did not resolve.
        const label stepsRun = runTime.timeIndex() - runTime.startTimeIndex();
        if (stepsRun <= 10)
        {
            FatalError
                << "    The solids pressure is too stiff for the implicit"
                << " particle-pressure solve.  Initial packing: max "
                << alpha1StartMax << " against alphaMax " << phase1.alphaMax()
                << " (constant/phaseProperties); a packing above alphaMax needs"
                << " a frictional model defined there (SchaefferAlphaMax)." << nl
                << "    GuoBoyce and SrivastavaSundaresan diverge at alphaMax:"
                << " start where dPf/dalpha is below about 1e7 Pa (see"
                << " frictionalCurves): GuoBoyce alpha <= alphaMax,"
                << " SrivastavaSundaresan (Fr 0.05, r 2, s 5)"
                << " alpha <= alphaMax - 0.025.  A smaller deltaT alone does"
                << " not make an over-packed start sound (3e-6 s runs, but the"
                << " bed is blown apart)." << nl;
        }
        else
        {
            FatalError
                << "    It ran " << stepsRun << " steps from a packing of at"
                << " most " << alpha1StartMax << " (alphaMax "
                << phase1.alphaMax() << "), so the bed was compacted during"
                << " the run (an impact on the base, a collapsing void) faster"
                << " than this time step resolves, and the implicit"
                << " particle-pressure solve of the frictional pressure"
                << " diverged." << nl
                << "    Lower maxCo in system/controlDict (time.max_co of a"
                << " vibroBed parameter file) or raise the steps per period"
                << " (maxDeltaT; time.min_steps_per_period), then restart from"
                << " the last written time (startFrom latestTime)." << nl;
        }
        FatalError << exit(FatalError);
    }

    if (aMax > alpha1Ceiling)
    {
        FatalErrorInFunction
            << alpha1.name() << " reached " << aMax << " at t = "
            << runTime.timeName() << ", above alphaMax " << phase1.alphaMax()
            << " (initial packing " << alpha1StartMax
            << ") by more than alphaMaxExcess " << alpha1MaxExcess
            << " (PIMPLE): the bed is being compacted past any packing the"
            << " frictional model holds, and the drag (1/alpha.air) is about to"
            << " overflow." << nl;
        if (frictionalPressureGradient == "explicit")
        {
            FatalError
                << "    frictionalPressureGradient explicit is on"
                << " (system/fvSolution PIMPLE): its strain-rate part of"
                << " grad(P_f) is not bounded by the"
                << " implicit particle-pressure term; run with implicit." << nl;
        }
        else
        {
            FatalError
                << "    Lower deltaT (maxCo, minStepsPerPeriod) or use a"
                << " frictional model that holds the packing"
                << " (SchaefferAlphaMax, GuoBoyce)." << nl;
        }
        FatalError << exit(FatalError);
    }
}
