/*---------------------------------------------------------------------------*\
    vibroBed: Srivastava-Sundaresan frictional-stress model (as in MFiX)
              for twoPhaseEulerFoam's kineticTheory.
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::kineticTheoryModels::frictionalStressModels::SrivastavaSundaresan

Description
    Critical-state pressure of Johnson & Jackson form

        P_c = Fr (alpha - alphaMinFriction)^r/(alphaMax - alpha)^s

    for alphaMinFriction < alpha <= alphaMax - delta, 0 below, continued
    linearly with its slope at alphaMax - delta above.  P_f and mu_f follow
    through the Srivastava-Sundaresan dilatancy ratio with
    zeta = sqrt(Theta/d_p^2 + S:S) (see vibroBedFrictionalStress); mu_f is
    capped at muMax, dP_f/dalpha is analytical at frozen strain rate.

    References:
        Srivastava, A., Sundaresan, S. (2003). Analysis of a frictional-
        kinetic model for gas-particle flow. Powder Technol. 129, 72-85.
        Johnson, P. C., Jackson, R. (1987). Frictional-collisional
        constitutive relations for granular materials, with application to
        plane shearing. J. Fluid Mech. 176, 67-93.
        Syamlal, M., Rogers, W., O'Brien, T. J. (1993). MFIX documentation:
        theory guide. DOE/METC-94/1004.

Usage
    constant/turbulenceProperties.particles, RAS { kineticTheoryCoeffs {
    \verbatim
        alphaMax                0.63;
        alphaMinFriction        0.5;
        frictionalStressModel   SrivastavaSundaresan;

        SrivastavaSundaresanCoeffs
        {
            Fr          0.05;   // [Pa] required
            r           2;      // required
            s           5;      // required
            phi         28.5;   // internal friction angle [deg], required
            delta       0.01;   // optional, default 0.01
            nCompaction 1.03;   // optional, default 1.03
            muMax       100;    // [Pa s] optional, default 100
        }
    \endverbatim
    } }
    and in system/controlDict:
        libs ("libvibroBedFrictionalStressModels.so");

SourceFiles
    SrivastavaSundaresanFrictionalStress.C
\*---------------------------------------------------------------------------*/

#ifndef SrivastavaSundaresanFrictionalStress_H
#define SrivastavaSundaresanFrictionalStress_H

#include "vibroBedFrictionalStress.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{

class SrivastavaSundaresan
:
    public vibroBedFrictionalStress
{
    // Private data

        //- Pressure coefficient
        dimensionedScalar Fr_;

        //- Exponent of (alpha - alphaMinFriction)
        scalar r_;

        //- Exponent of (alphaMax - alpha)
        scalar s_;

        //- Offset below alphaMax where the linear continuation starts
        scalar delta_;


    // Private member functions

        void readCoeffs();

        //- Power-law P_c and slope at alpha (below alphaMax - delta)
        void powerLaw
        (
            const scalar alpha,
            const scalar alphaMinFriction,
            const scalar alphaMax,
            scalar& Pc,
            scalar& PcPrime
        ) const;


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
    TypeName("SrivastavaSundaresan");


    // Constructors

        SrivastavaSundaresan(const dictionary& dict);


    //- Destructor
    virtual ~SrivastavaSundaresan() = default;


    // Member Functions

        using vibroBedFrictionalStress::criticalPressure;

        virtual bool read();
};


} // End namespace frictionalStressModels
} // End namespace kineticTheoryModels
} // End namespace Foam

#endif
