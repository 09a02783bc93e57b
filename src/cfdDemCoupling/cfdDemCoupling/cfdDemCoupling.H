/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     cfdDemCoupling.H
    Purpose:  The gas side of an unresolved CFD-DEM coupling to an in-process
              LIGGGHTS run: void fraction, implicit momentum exchange
              (Ksl, Us), particle forces (drag + pressure gradient), guards,
              restart and particle dumps.
    License:  GPL-3.0-or-later

Description
    One coupling step (driven by vibratedCfdDemFoam):
      1. evolve(gEff): LIGGGHTS gravity := g_eff, run couplingInterval steps;
      2. update(U):    gather particles, void fraction, per-particle drag
                       coefficient C_i (with the previous gas velocity), and
                       the gas-side fields
                         Ksl = sum_i C_i / (rho_g V_c)          [1/s]
                         Us  = sum_i C_i u_i / sum_i C_i        [m/s]
                       so the gas momentum gets -Ksl (U - Us), implicit in U;
      3. (gas solve)
      4. sendForces(U, p): F_i = C_i (U_c - u_i) - V_i grad(p) to LIGGGHTS,
                       with the same C_i, so drag is exchanged exactly.
    Coarse graining: parcels of diameter d_parcel = cg d_p carry cg^3
    particles; C_i = cg^3 C(eps, d_p) with the physical d_p.

Usage
    constant/couplingProperties:
    \verbatim
    liggghtsInput           "in.liggghts";          // relative to the case
    liggghtsRestartInput    "in.liggghts.restart";  // used when startTime > 0
    couplingInterval        10;     // DEM steps per CFD step
    voidFractionModel       divided;
    dragModel               GidaspowErgunWenYu;
    pressureGradientForce   on;
    coarseGrainingFactor    1;      // d_parcel/d_p >= 1
    minVoidFraction         0.2;    // warn below
    rayleighFraction        0.2;    // stop if dt_DEM > this * t_Rayleigh
    // youngsModulus 5e6; poissonsRatio 0.3;  // else read from LIGGGHTS
    particleDumpInterval    0;      // [s], 0: none; dump custom/vtk to post/
    recordForces            off;    // on: forceRecord/ (see forceRecord.H)
    \endverbatim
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

        label couplingInterval_;
        scalar cg_;
        scalar minVoidFraction_;
        scalar rayleighFraction_;
        scalar dumpInterval_;

        autoPtr<liggghtsBridge> dem_;

        //- Per-interval forces and gravity for a LIGGGHTS-only replay
        //  (recordForces on)
        autoPtr<forceRecord> record_;
        autoPtr<voidFractionModel> voidFraction_;
        autoPtr<dragModel> drag_;
        pressureGradientForce pressureGradient_;

        particleSet parts_;
        labelList centreCell_;
        scalarField C_;
        label nLostTotal_;
        scalar mappedVolume_;

        volScalarField voidfraction_;
        volScalarField Ksl_;
        volVectorField Us_;

        // timings [s]
        scalar tDEM_, tExchange_, tMap_;

        //- Finer split (wall and CPU) of the coupling and, filled by the
        //  solver, of the gas side
        couplingTimers timers_;


    // Private Member Functions

        fileName caseDir() const;
        fileName restartFile(const word& timeName) const;
        void checkTimeStep() const;

public:

    cfdDemCoupling
    (
        const fvMesh& mesh,
        const scalar rhoGas,
        const scalar muGas
    );

    cfdDemCoupling(const cfdDemCoupling&) = delete;
    void operator=(const cfdDemCoupling&) = delete;


    // Access

        const volScalarField& voidfraction() const { return voidfraction_; }
        const volScalarField& Ksl() const { return Ksl_; }
        const volVectorField& Us() const { return Us_; }
        const particleSet& particles() const { return parts_; }
        liggghtsBridge& dem() { return dem_.ref(); }
        couplingTimers& timers() { return timers_; }

        //- CFD time step implied by the DEM step and coupling interval
        scalar deltaT() const;

        //- Sum of particle (parcel) volumes [m^3]
        scalar particleVolume() const;

        //- Particle volume mapped to cells (all ranks) [m^3]
        scalar mappedVolume() const { return mappedVolume_; }


    // Coupling step

        void evolve(const vector& gEff);
        void update(const volVectorField& U);
        void sendForces(const volVectorField& U, const volScalarField& p);

        //- At write times: LIGGGHTS restart beside the time directory
        void write();

        //- Print the time spent in DEM, exchange and mapping, the finer
        //  split of couplingTimers and LIGGGHTS' own loop breakdown
        void printTimings() const;
};

} // End namespace Foam

#endif
