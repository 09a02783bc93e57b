/*---------------------------------------------------------------------------*\
    vibroBed: Beetstra-van der Hoef-Kuipers drag of the CFD-DEM
              coupling (lattice-Boltzmann data)
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::dragModels::Beetstra

Description
    Beetstra et al. (2007), monodisperse form with phi = 1 - eps:

        F = 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi))
          + 0.413 Re/(24 eps^2) [1/eps + 3 phi eps + 8.4 Re^-0.343]
                              / [1 + 10^(3 phi) Re^(-(1 + 4 phi)/2)]
        C = 3 pi mu d eps F

    (F normalised by the Stokes drag on the superficial slip eps |Ur|).

    Reference:
        Beetstra, R., van der Hoef, M. A., Kuipers, J. A. M. (2007). Drag
        force of intermediate Reynolds number flow past mono- and bidisperse
        arrays of spheres. AIChE J. 53, 489-501.

Usage
    constant/couplingProperties:
    \verbatim
    dragModel   Beetstra;
    \endverbatim

SourceFiles
    Beetstra.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_dragModels_Beetstra_H
#define vibroBed_cfdDem_dragModels_Beetstra_H

#include "dragModel.H"

namespace Foam
{
namespace cfdDem
{
namespace dragModels
{

class Beetstra
:
    public dragModel
{
public:

    //- Runtime type information
    TypeName("Beetstra");


    // Constructors

        explicit Beetstra(const dictionary& dict);


    //- Destructor
    virtual ~Beetstra() = default;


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
