/*---------------------------------------------------------------------------*\
    vibroBed: Guo-Boyce frictional-stress model (critical-state pressure
              from the inertial-number dilation law) for kineticTheory.
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::kineticTheoryModels::frictionalStressModels::GuoBoyce

Description
    Frictional stress of the PNAS 2021 paper on structured bubbling in
    vibrated gas-fluidized beds (Guo, Boyce et al.), in the complete form the
    authors published in MFiX (FRICTION_MODEL = GUO_BOYCE).  The dilation law
    alpha = alphaMax - (alphaMax - alphaMinFriction) I, with the inertial
    number I = gammaDot d_p/sqrt(p/rho_p), gives the critical-state pressure

        K   = rho_p [(alphaMax - alphaMinFriction) gammaDot d_p]^2
        P_c = 0                                 alpha <= alphaMinFriction
        P_c = K n_t/(alphaMax - alpha)^2        up to alphaMax - delta
              n_t = (2/pi) atan(transitionSlope (alpha - alphaMinFriction))
        P_c = K/delta^2
            + schaefferCoeff (alpha - alphaMax + delta)^schaefferExponent
                                                above alphaMax - delta

    P_f, mu_f follow from P_c through the Srivastava-Sundaresan dilatancy
    ratio (see vibroBedFrictionalStress), mu_f capped at muMax; dP_f/dalpha
    is the analytical derivative at frozen gammaDot.  gammaDot (no Theta)
    enters P_c, zeta (with Theta) enters X and mu_f.

    References:
        Guo, Q., Zhang, Y., Padash, A., Xi, K., Kovar, T. M., Boyce, C. M.
        (2021). Dynamically structured bubbling in vibrated gas-fluidized
        granular materials. PNAS 118(35), e2108647118.
        Srivastava, A., Sundaresan, S. (2003). Analysis of a frictional-
        kinetic model for gas-particle flow. Powder Technol. 129, 72-85.
        Schaeffer, D. G. (1987). Instability in the evolution equations
        describing incompressible granular flow. J. Diff. Eq. 66, 19-50.

Usage
    constant/turbulenceProperties.particles, RAS { kineticTheoryCoeffs {
    \verbatim
        alphaMax                0.63;
        alphaMinFriction        0.5;
        frictionalStressModel   GuoBoyce;

        GuoBoyceCoeffs
        {
            phi                 28.5; // friction angle [deg], required
            delta               0.01;   // optional, default 0.01
            transitionSlope     1e4;    // optional, default 1e4
            schaefferCoeff      1e24;   // [Pa] optional, default 1e24
            schaefferExponent   10;     // optional, default 10
            nCompaction         1.03;   // optional, default 1.03
            muMax               100;    // [Pa s] optional, default 100
            strainRate          cellCentred; // or faceAveraged, optional
        }
    \endverbatim
    } }
    and in system/controlDict:
        libs ("libvibroBedFrictionalStressModels.so");

SourceFiles
    GuoBoyceFrictionalStress.C
\*---------------------------------------------------------------------------*/

#ifndef GuoBoyceFrictionalStress_H
#define GuoBoyceFrictionalStress_H

#include "vibroBedFrictionalStress.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{

class GuoBoyce
:
    public vibroBedFrictionalStress
{
    // Private data

        //- Offset below alphaMax where the Schaeffer branch starts
        scalar delta_;

        //- Slope of the atan transition at alphaMinFriction
        scalar transitionSlope_;

        //- Prefactor of the over-packing term
        dimensionedScalar schaefferCoeff_;

        //- Exponent of the over-packing term
        scalar schaefferExponent_;


    // Private member functions

        void readCoeffs();


protected:

        virtual scalar minAlphaGap() const
        {
            return delta_;
        }

        virtual void criticalPressure
        (
            const state& s,
            const scalar alphaMinFriction,
            const scalar alphaMax,
            scalar& Pc,
            scalar& PcPrime
        ) const;


public:

    //- Runtime type information
    TypeName("GuoBoyce");


    // Constructors

        GuoBoyce(const dictionary& dict);


    //- Destructor
    virtual ~GuoBoyce() = default;


    // Member Functions

        using vibroBedFrictionalStress::criticalPressure;

        virtual bool read();
};


} // End namespace frictionalStressModels
} // End namespace kineticTheoryModels
} // End namespace Foam

#endif
