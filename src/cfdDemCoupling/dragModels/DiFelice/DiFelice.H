/*---------------------------------------------------------------------------*\
    vibroBed: Di Felice drag of the CFD-DEM coupling (voidage function
              eps^-chi)
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::dragModels::DiFelice

Description
    Di Felice (1994):

        F   = 1/2 Cd rho (pi d^2/4) eps^2 |Ur| Ur eps^-chi
        Cd  = (0.63 + 4.8/sqrt(Re))^2
        chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2/2)

    so C = 1/2 Cd rho (pi d^2/4) eps^(2 - chi) |Ur|, with Cd |Ur| written
    so that it stays finite as Re -> 0.

    Reference:
        Di Felice, R. (1994). The voidage function for fluid-particle
        interaction systems. Int. J. Multiphase Flow 20, 153-159.

Usage
    constant/couplingProperties:
    \verbatim
    dragModel   DiFelice;
    \endverbatim

SourceFiles
    DiFelice.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_dragModels_DiFelice_H
#define vibroBed_cfdDem_dragModels_DiFelice_H

#include "dragModel.H"

namespace Foam
{
namespace cfdDem
{
namespace dragModels
{

class DiFelice
:
    public dragModel
{
public:

    //- Runtime type information
    TypeName("DiFelice");


    // Constructors

        explicit DiFelice(const dictionary& dict);


    //- Destructor
    virtual ~DiFelice() = default;


    // Member Functions

        //- Per-particle drag coefficient [kg/s]
        virtual scalar coeff
        (
            const scalar eps,
            const scalar d,
            const scalar magUr,
            const scalar rho,
            const scalar mu
        ) const;
};

} // End namespace dragModels
} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //
