/*---------------------------------------------------------------------------*\
    vibroBed: vibratedCfdDemFoam - volume-averaged gas momentum
    License: GPL-3.0-or-later

        d(eps U)/dt + div(phi U) - div(eps nu (grad U + dev2 grad U^T))
          = -eps grad p + eps g_eff - Ksl (U - Us)     (p, Ksl kinematic)
\*---------------------------------------------------------------------------*/

const volScalarField epsNu("epsNu", voidfraction*nu);

fvVectorMatrix UEqn
(
    fvm::ddt(voidfraction, U)
  + fvm::div(phi, U)
  - fvm::laplacian(epsNu, U)
  - fvc::div(epsNu*dev2(T(fvc::grad(U))))
 ==
    voidfraction*gEff
  + Ksl*Us
  - fvm::Sp(Ksl, U)
);

UEqn.relax();

if (piso.momentumPredictor())
{
    solve(UEqn == -voidfraction*fvc::grad(p));
}
