/*---------------------------------------------------------------------------*\
    vibroBed: Schaeffer frictional-stress model switching on at alphaMax
              (the MFiX / paper form) for twoPhaseEulerFoam's kineticTheory.
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::kineticTheoryModels::frictionalStressModels::SchaefferAlphaMax

Description
    Schaeffer's plastic-flow closure as MFiX and the PNAS 2021 paper use it:

        P_f  = coeff (alpha - alphaMax)^exponent     for alpha > alphaMax
             = 0                                     otherwise
        dP_f/dalpha = coeff exponent (alpha - alphaMax)^(exponent - 1)
        mu_f = P_f sin(phi)/(2 sqrt(I2D)),  I2D = S:S/2,  capped at muMax

    with coeff = 1e24 Pa and exponent = 10 by default.  OpenFOAM's own
    "Schaeffer" model switches on at alphaMinFriction instead, which makes
    the pressure many orders of magnitude larger in the usual range.

    References:
        Schaeffer, D. G. (1987). Instability in the evolution equations
        describing incompressible granular flow. J. Diff. Eq. 66, 19-50.
        Syamlal, M., Rogers, W., O'Brien, T. J. (1993). MFIX documentation:
        theory guide. DOE/METC-94/1004.

Usage
    constant/turbulenceProperties.particles, RAS { kineticTheoryCoeffs {
    \verbatim
        alphaMax                0.63;
        alphaMinFriction        0.5;
        frictionalStressModel   SchaefferAlphaMax;

        SchaefferAlphaMaxCoeffs
        {
            phi         28.5;   // internal friction angle [deg], required
            coeff       1e24;   // [Pa] optional, default 1e24
            exponent    10;     // optional, default 10
            muMax       100;    // [Pa s] optional, default 100
        }
    \endverbatim
    } }
    and in system/controlDict:
        libs ("libvibroBedFrictionalStressModels.so");

SourceFiles
    SchaefferAlphaMaxFrictionalStress.C
\*---------------------------------------------------------------------------*/

#ifndef SchaefferAlphaMaxFrictionalStress_H
#define SchaefferAlphaMaxFrictionalStress_H

#include "vibroBedFrictionalStress.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{

class SchaefferAlphaMax
:
    public vibroBedFrictionalStress
{
    // Private data

        //- Pressure prefactor
        dimensionedScalar coeff_;

        //- Exponent
        scalar exponent_;


    // Private member functions

        void readCoeffs();


protected:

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
    TypeName("SchaefferAlphaMax");


    // Constructors

        SchaefferAlphaMax(const dictionary& dict);


    //- Destructor
    virtual ~SchaefferAlphaMax() = default;


    // Member Functions

        using vibroBedFrictionalStress::criticalPressure;

        virtual bool read();
};


} // End namespace frictionalStressModels
} // End namespace kineticTheoryModels
} // End namespace Foam

#endif
