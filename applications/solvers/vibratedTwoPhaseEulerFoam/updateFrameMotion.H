/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - effective gravity of the new time
    level: g = g_lab - a(t), gh/ghf recomputed, p_rgh made consistent with p
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/
{
    const scalar t = runTime.value();
    const vector x(frame.displacement(t));
    const vector v(frame.velocity(t));
    const vector a(frame.acceleration(t));

    if (frame.active())
    {
        // The registered g is referenced by the phase pairs and looked up by
        // the boundary conditions (prghPressure...): update it in place
        gRef.value() = frame.gEffective(gLab.value(), t);

        const dimensionedScalar ghRefNow
        (
            "ghRef",
            g.dimensions()*dimLength,
            (g.value() & gAxis)*hRef.value()
        );
        gh = (g & mesh.C()) - ghRefNow;
        ghf = (g & mesh.Cf()) - ghRefNow;

        // Keep the static pressure continuous across the change of g (the
        // fixedFluxPressure gradients are reset by the pressure equation)
        p_rgh = p - fluid.rho()*gh;
    }

    Info<< "Frame: x = " << x << " v = " << v << " a = " << a
        << " gEff = " << g.value() << endl;

    frameLog.write(t, gLab.value());
}
