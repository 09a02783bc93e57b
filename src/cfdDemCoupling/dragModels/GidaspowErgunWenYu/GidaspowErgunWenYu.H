/*---------------------------------------------------------------------------*\
    vibroBed: Gidaspow drag of the CFD-DEM coupling: Ergun below
              eps = 0.8, Wen-Yu above
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::dragModels::GidaspowErgunWenYu

Description
    Gidaspow (1994), with Ergun (1952) for the dense and Wen & Yu (1966)
    for the dilute side:

        eps <  0.8:  beta = 150 (1 - eps)^2 mu/(eps d^2)
                          + 1.75 (1 - eps) rho |Ur|/d
        eps >= 0.8:  beta = 3/4 Cd eps (1 - eps) rho |Ur|/d eps^-2.65
                     Cd = 24/Re (1 + 0.15 Re^0.687)   Re < 1000
                        = 0.44                        Re >= 1000

    and C = beta V_p/(1 - eps), written so that C stays finite as eps -> 1
    and Re -> 0.

    References:
        Gidaspow, D. (1994). Multiphase Flow and Fluidization. Academic
        Press.
        Ergun, S. (1952). Fluid flow through packed columns. Chem. Eng.
        Prog. 48, 89-94.
        Wen, C. Y., Yu, Y. H. (1966). Mechanics of fluidization. Chem. Eng.
        Prog. Symp. Ser. 62, 100-111.

Usage
    constant/couplingProperties:
    \verbatim
    dragModel   GidaspowErgunWenYu;
    \endverbatim

SourceFiles
    GidaspowErgunWenYu.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_dragModels_GidaspowErgunWenYu_H
#define vibroBed_cfdDem_dragModels_GidaspowErgunWenYu_H

#include "dragModel.H"

namespace Foam
{
namespace cfdDem
{
namespace dragModels
{

class GidaspowErgunWenYu
:
    public dragModel
{
public:

    //- Runtime type information
    TypeName("GidaspowErgunWenYu");


    // Constructors

        explicit GidaspowErgunWenYu(const dictionary& dict);


    //- Destructor
    virtual ~GidaspowErgunWenYu() = default;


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
