/*---------------------------------------------------------------------------*\
    vibroBed: vibratedTwoPhaseEulerFoam - state a restarted run needs before
    its first step ("nothing lost").
    Upstream twoPhaseEulerFoam restarts lose state (measured on the 8 x 16
    bed at Gamma 1.5, restart after 60 steps, 60 more steps: 3e-3 of the
    range in Theta, 1.3e-3 in U.particles, 4e-4 in alpha):
    - the kinetic-theory model keeps gs0, lambda and kappa in members that
      are not written, zero until its first correct(): correct() the phase
      turbulence once with a vanishing time step, which leaves Theta as read
      (its ddt term dominates) and rebuilds the coefficients;
    - old-time levels (below);
    - DDtU1/DDtU2 of the virtual mass (createRestartableDDtU.H).
    With the three, the same test gives 3e-4 (Theta), 1.2e-4 (U.particles),
    7e-5 (alpha): not bit-identical; tests/restart/test_restart_tfm.py.
    Applies to a start at t > 0 only (a fresh run is unchanged).
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

if (runTime.timeIndex() > 0 || runTime.value() > 0)
{
    const scalar restartDeltaT = runTime.deltaTValue();
    runTime.setDeltaT(1e-30*restartDeltaT, false);
    Info<< "Restart at t = " << runTime.timeName()
        << ": rebuilding the phase turbulence coefficients" << endl;
    fluid.correctTurbulence();
    runTime.setDeltaT(restartDeltaT, false);

    // Old-time levels.  A field keeps its previous time level only once it
    // has one; after a restart none has, so a field changed in the first
    // step before its old time is first asked for (p_rgh in the frame update,
    // alpha2 = 1 - alpha1 before ddt(alpha2, rho2) in the pressure equation)
    // would take the changed value as its old one.  Asking for every old time
    // now makes them the restored fields, as in the uninterrupted run.
    alpha1.oldTime();
    alpha2.oldTime();
    U1.oldTime();
    U2.oldTime();
    phi1.oldTime();
    phi2.oldTime();
    rho1.oldTime();
    rho2.oldTime();
    p.oldTime();
    p_rgh.oldTime();
    fluid.phi().oldTime();
}
