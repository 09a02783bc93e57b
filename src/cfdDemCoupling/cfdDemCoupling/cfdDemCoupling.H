/*---------------------------------------------------------------------------*\
    vibroBed: gas side of the unresolved CFD-DEM coupling to an in-process
              LIGGGHTS run
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDemCoupling

Description
    Void fraction, implicit momentum exchange (Ksl, Us), particle forces
    (drag + pressure gradient), guards, restart and particle dumps of
    vibratedCfdDemFoam.  One coupling step is a sequence of pieces, one per
    exchanged quantity (as a preCICE adapter reads and writes its data one
    quantity at a time); evolve, update and sendForces run them in this
    order:

      evolve(gEff)
        1. writeGravity(gEff)   g_eff -> LIGGGHTS gravity (+ force record)
        2. advanceDem()         LIGGGHTS runs couplingInterval steps
      update(U)
        3. readParticles()      positions, velocities, diameters, densities
                                <- LIGGGHTS (all ranks); lost particles
        4. locateParticles()    cell of each particle centre; particles
                                outside the gas mesh
        5. updateVoidFraction() eps = 1 - V_s/V_c and its guards
        6. updateExchange(U)    per-particle drag coefficient C_i (with the
                                previous gas velocity) and
                                  Ksl = sum_i C_i/(rho_g V_c)        [1/s]
                                  Us  = sum_i C_i u_i/sum_i C_i      [m/s]
                                so the gas momentum gets -Ksl (U - Us),
                                implicit in U
      (gas solve)
      sendForces(U, p)
        7. computeForces(U, p)  F_i = C_i (U_c - u_i) - V_i grad(p), the
                                same C_i, so drag is exchanged exactly
        8. writeForces()        sum over ranks -> LIGGGHTS (+ record)

    Each piece is timed in its own couplingTimers section (setGravity, DEM,
    gather, locate, voidFraction, drag, forces, setForces).  Reductions go
    through Pstream; only liggghtsBridge calls MPI.

    Coarse graining: parcels of diameter d_parcel = cg d_p carry cg^3
    particles; C_i = cg^3 C(eps, d_p) with the physical d_p.

Usage
    constant/couplingProperties:
    \verbatim
    liggghtsInput           "in.liggghts";          // relative to the case
    liggghtsRestartInput    "in.liggghts.restart";  // used when startTime > 0
    couplingInterval        10;     // DEM steps per CFD step, >= 1
    voidFractionModel       divided;            // centre | divided
    dragModel               GidaspowErgunWenYu; // | DiFelice | Beetstra
    pressureGradientForce   on;
    coarseGrainingFactor    1;      // d_parcel/d_p, >= 1, default 1
    minVoidFraction         0.2;    // warn below; (0, 1), default 0.2
    rayleighFraction        0.2;    // stop if dt_DEM > this t_Rayleigh;
                                    // (0, 1], default 0.2
    youngsModulus           5e6;    // [Pa] > 0, optional: else from the
    poissonsRatio           0.3;    // [0, 0.5), optional: LIGGGHTS script
    particleDumpInterval    0;      // [s] >= 0, 0: none; dump custom/vtk
                                    // to post/
    recordForces            off;    // on: forceRecord/ (see forceRecord.H)
    \endverbatim

SourceFiles
    cfdDemCoupling.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDemCoupling_H
#define vibroBed_cfdDemCoupling_H

#include "fvMesh.H"
#include "volFields.H"
#include "IOdictionary.H"
#include "liggghtsBridge.H"
#include "voidFractionModel.H"
#include "dragModel.H"
#include "pressureGradientForce.H"
#include "couplingTimers.H"
#include "forceRecord.H"

namespace Foam
{

class cfdDemCoupling
{
    // Private data

        const fvMesh& mesh_;
        IOdictionary dict_;
        scalar rhoG_;
        scalar muG_;

        // Coefficients

            label couplingInterval_;
            scalar cg_;
            scalar minVoidFraction_;
            scalar rayleighFraction_;
            scalar dumpInterval_;

        autoPtr<cfdDem::liggghtsBridge> dem_;

        //- Per-interval forces and gravity for a LIGGGHTS-only replay
        //  (recordForces on)
        autoPtr<cfdDem::forceRecord> record_;
        autoPtr<cfdDem::voidFractionModel> voidFraction_;
        autoPtr<cfdDem::dragModel> drag_;
        cfdDem::pressureGradientForce pressureGradient_;

        //- Every particle (same order on all ranks)
        cfdDem::particleSet parts_;

        //- Cell of each particle centre on this rank, -1 elsewhere
        labelList centreCell_;

        //- Per-particle drag coefficient [kg/s] (0 off this rank)
        scalarField C_;

        //- Per-particle fluid force [N] of the last computeForces (this
        //  rank's part until writeForces sums it)
        vectorField F_;

        label nLostTotal_;
        scalar mappedVolume_;

        volScalarField voidfraction_;
        volScalarField Ksl_;
        volVectorField Us_;

        //- Wall and CPU time of each piece and, filled by the solver, of
        //  the gas side
        cfdDem::couplingTimers timers_;


    // Private Member Functions

        fileName caseDir() const;
        fileName restartFile(const word& timeName) const;
        void checkTimeStep() const;


public:

    // Constructors

        //- Read constant/couplingProperties, start LIGGGHTS and gather the
        //  particles once
        cfdDemCoupling
        (
            const fvMesh& mesh,
            const scalar rhoGas,
            const scalar muGas
        );

        //- No copy
        cfdDemCoupling(const cfdDemCoupling&) = delete;
        void operator=(const cfdDemCoupling&) = delete;


    // Access

        const volScalarField& voidfraction() const
        {
            return voidfraction_;
        }

        const volScalarField& Ksl() const
        {
            return Ksl_;
        }

        const volVectorField& Us() const
        {
            return Us_;
        }

        const cfdDem::particleSet& particles() const
        {
            return parts_;
        }

        cfdDem::liggghtsBridge& dem()
        {
            return dem_.ref();
        }

        cfdDem::couplingTimers& timers()
        {
            return timers_;
        }

        //- CFD time step implied by the DEM step and coupling interval
        scalar deltaT() const;

        //- Sum of particle (parcel) volumes [m^3]
        scalar particleVolume() const;

        //- Particle volume mapped to cells (all ranks) [m^3]
        scalar mappedVolume() const
        {
            return mappedVolume_;
        }


    // Coupling step: one piece per exchanged quantity (in this order)

        //- Gravity out: g_eff to LIGGGHTS (and to the force record)
        void writeGravity(const vector& gEff);

        //- Advance LIGGGHTS by couplingInterval DEM steps
        void advanceDem();

        //- Particles in: gather every particle from LIGGGHTS, warn about
        //  particles that left the DEM domain
        void readParticles();

        //- Cell of each particle centre, warn about centres outside the
        //  gas mesh
        void locateParticles();

        //- Void fraction from the particle volumes; stop at eps <= 0, warn
        //  below minVoidFraction
        void updateVoidFraction();

        //- Drag coefficients C_i from the gas velocity U and the gas-side
        //  exchange fields Ksl and Us
        void updateExchange(const volVectorField& U);

        //- Per-particle forces from U and the kinematic pressure p, on the
        //  particles whose centre cell this rank holds
        void computeForces(const volVectorField& U, const volScalarField& p);

        //- Forces out: sum over ranks, to LIGGGHTS (and to the record)
        void writeForces();


    // Coupling step, composed

        //- writeGravity(gEff), advanceDem()
        void evolve(const vector& gEff);

        //- readParticles(), locateParticles(), updateVoidFraction(),
        //  updateExchange(U)
        void update(const volVectorField& U);

        //- computeForces(U, p), writeForces()
        void sendForces(const volVectorField& U, const volScalarField& p);


    // Output

        //- At write times: LIGGGHTS restart beside the time directory
        void write();

        //- Print the time spent in DEM, exchange and mapping, the split of
        //  couplingTimers and LIGGGHTS' own loop breakdown
        void printTimings() const;
};

} // End namespace Foam

#endif

// ************************************************************************* //
