/*---------------------------------------------------------------------------*\
    vibroBed: common base of the vibroBed frictional-stress models
              (Guo-Boyce, Srivastava-Sundaresan, Schaeffer with the alpha_max
              switch) for twoPhaseEulerFoam's kineticTheory model.
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress

Description
    Abstract intermediate class between the upstream frictionalStressModel
    interface and the vibroBed models.  A derived model supplies only the
    critical-state pressure P_c(alpha, gammaDot, d_p, rho_p) and its
    derivative at frozen strain rate; this class turns it into the
    frictional pressure, its derivative and the frictional viscosity:

      - dilatant models (Srivastava & Sundaresan 2003 form, as in MFiX):
            n     = sqrt(3)/(2 sin(phi))   if div(U) >= 0   (dilation)
                  = nCompaction (1.03)     if div(U) <  0   (compaction)
            zeta  = sqrt(Theta/d_p^2 + S:S)
            X     = div(U)/(sqrt(2) n sin(phi) zeta)
            P_f/P_c = (1 - X)^(n-1),  0 where X > 1,
                      capped at (n/(n-1))^(n-1) (then mu_f = 0)
            mu_f  = sqrt(2) P_f sin(phi) [n - (n-1)(P_f/P_c)^(1/(n-1))]/(2 zeta)
      - non-dilatant models (Schaeffer 1987 form):
            P_f = P_c,   mu_f = P_f sin(phi)/(2 sqrt(I2D)),  I2D = S:S/2
    with D = symm(grad(U)), S = dev(D), gammaDot = sqrt(2 S:S).  mu_f is
    capped at muMax, and the kinematic viscosity handed to kineticTheory is
    nu_f = mu_f/(rho_p alpha).  P_f' = (P_f/P_c) dP_c/dalpha.

    The upstream interface passes neither the strain rate nor Theta: grad(U)
    is taken from phase.U() and Theta from the registered field
    Theta.<phase> (0 with a one-time warning when it does not exist).
    alphaMax and alphaMinFriction are those kineticTheory passes in.

    Denominators are floored: zeta and gammaDot at 1e-12 1/s.

    Strain rate (optional entry strainRate of <Model>Coeffs):
      - cellCentred (default): S:S from the cell-centred gradient
        symm(fvc::grad(U)), as kineticTheory computes it.
      - faceAveraged: S:S evaluated on every face from the face gradient
        (interpolated cell gradient with its normal part replaced by the
        compact snGrad(U)) and area-averaged to the cell; div(U) stays
        cell-centred.  A cell-to-cell (odd-even) oscillation of U has a zero
        central-difference gradient, so the cell-centred shear rate cannot
        see it and a shear-rate-dependent model (Guo-Boyce: P_c ~ gammaDot^2,
        mu_f ~ gammaDot) gives it neither pressure nor viscosity; the face
        average measures it, as a staggered-grid code (MFiX) does.

SourceFiles
    vibroBedFrictionalStress.C
\*---------------------------------------------------------------------------*/

#ifndef vibroBedFrictionalStress_H
#define vibroBedFrictionalStress_H

#include "frictionalStressModel.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{

class vibroBedFrictionalStress
:
    public frictionalStressModel
{
public:

    //- Local state of one cell or face
    struct state
    {
        scalar alpha;       //!< solids fraction
        scalar divU;        //!< tr(D) [1/s]
        scalar SS;          //!< S:S [1/s^2]
        scalar gammaDot;    //!< sqrt(2 S:S) [1/s]
        scalar zeta;        //!< sqrt(Theta/d^2 + S:S) [1/s]
        scalar d;           //!< particle diameter [m]
        scalar rho;         //!< particle density [kg/m^3]
    };

    //- Model values at one state
    struct values
    {
        scalar Pc;          //!< critical-state pressure [Pa]
        scalar PcPrime;     //!< dP_c/dalpha at frozen strain rate [Pa]
        scalar ratio;       //!< P_f/P_c
        scalar Pf;          //!< frictional pressure [Pa]
        scalar PfPrime;     //!< dP_f/dalpha [Pa]
        scalar mu;          //!< dynamic frictional viscosity [Pa s]
    };

    //- Which quantity a field evaluation returns
    enum class quantity { Pc, Pf, PfPrime, nu };

    //- Floor of zeta and gammaDot in denominators [1/s]
    static const scalar rateMin;


protected:

    // Protected data

        //- Model sub-dictionary <TypeName>Coeffs (copy, for re-reading)
        dictionary coeffDict_;

        //- Model name (for messages)
        const word modelName_;

        //- Dilatant (Srivastava-Sundaresan ratio) or Schaeffer viscosity
        const bool dilatant_;

        //- Angle of internal friction [rad]
        scalar phi_;

        //- Exponent n under compaction
        scalar nCompaction_;

        //- Viscosity cap
        dimensionedScalar muMax_;

        //- Theta-missing warning issued
        mutable bool ThetaWarned_;

        //- Strain-rate evaluation: false = cellCentred, true = faceAveraged
        bool faceAveragedStrainRate_;


    // Protected member functions

        //- Read a scalar entry, checking  lower < value (< upper)
        static scalar readChecked
        (
            const dictionary& dict,
            const word& key,
            const scalar lower,
            const scalar upper,
            const bool required,
            const scalar deflt
        );

        //- Read and check the common coefficients
        void readCommon();

        //- Check alphaMinFriction < alphaMax (and a model-specific gap)
        void checkAlphaLimits
        (
            const scalar alphaMinFriction,
            const scalar alphaMax,
            const dictionary* dictPtr
        ) const;

        //- Smallest admissible alphaMax - alphaMinFriction (0 by default)
        virtual scalar minAlphaGap() const
        {
            return 0;
        }

        //- Check the limits found in kineticTheoryCoeffs, if present
        void checkDictAlphaLimits() const;

        //- Cell tensor with tr = tr(Dcell) and S:S = the face-area average
        //  of the face S:S of U, from its cell gradient gradU (only these
        //  two invariants are used)
        static tmp<volSymmTensorField> faceAveragedD
        (
            const volVectorField& U,
            const volTensorField& gradU,
            const volSymmTensorField& Dcell
        );

        //- Critical-state pressure and its derivative [Pa]
        virtual void criticalPressure
        (
            const state& s,
            const scalar alphaMinFriction,
            const scalar alphaMax,
            scalar& Pc,
            scalar& PcPrime
        ) const = 0;

        //- Evaluate a quantity on a set of cells or faces
        void evaluateField
        (
            const scalarField& alpha,
            const symmTensorField& D,
            const scalarField* ThetaPtr,
            const scalarField& d,
            const scalarField& rho,
            const scalarField* pfKinPtr,
            const scalar alphaMinFriction,
            const scalar alphaMax,
            const quantity q,
            scalarField& result
        ) const;


public:

    // Constructors

        vibroBedFrictionalStress
        (
            const dictionary& dict,
            const word& modelName,
            const bool dilatant
        );


    //- Destructor
    virtual ~vibroBedFrictionalStress() = default;


    // Member Functions

        //- Local state from D = symm(grad(U)), Theta, d and rho
        static state makeState
        (
            const scalar alpha,
            const symmTensor& D,
            const scalar Theta,
            const scalar d,
            const scalar rho
        );

        //- All model values at one state
        values evaluate
        (
            const state& s,
            const scalar alphaMinFriction,
            const scalar alphaMax
        ) const;

        //- Dilatancy ratio P_f/P_c and whether it hit the cap
        scalar dilatancyRatio(const state& s, bool& capped) const;

        //- Dynamic viscosity for a given P_f [Pa s] (capped at muMax)
        scalar viscosity
        (
            const state& s,
            const scalar Pf,
            const scalar ratio,
            const bool capped
        ) const;

        //- Evaluate one quantity as a field over the phase
        tmp<volScalarField> field
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax,
            const quantity q,
            const volScalarField* pfKinPtr = nullptr,
            const volSymmTensorField* DPtr = nullptr
        ) const;

        //- Critical-state pressure field [Pa]
        tmp<volScalarField> criticalPressure
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const;

        //- Frictional pressure [Pa]
        virtual tmp<volScalarField> frictionalPressure
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const;

        //- dP_f/dalpha at frozen strain rate [Pa]
        virtual tmp<volScalarField> frictionalPressurePrime
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const;

        //- Kinematic frictional viscosity [m^2/s] from pf/rho and
        //  D = symm(grad(U)), as kineticTheory passes them
        virtual tmp<volScalarField> nu
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax,
            const volScalarField& pf,
            const volSymmTensorField& D
        ) const;

        //- Re-read the common coefficients
        virtual bool read();
};


} // End namespace frictionalStressModels
} // End namespace kineticTheoryModels
} // End namespace Foam

#endif
