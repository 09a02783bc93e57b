/*---------------------------------------------------------------------------*\
    vibroBed: run-time-selectable gas-particle drag law of the CFD-DEM
              coupling
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::dragModel

Description
    A drag law returns the per-particle coefficient C [kg/s] of one physical
    particle of diameter d in gas of void fraction eps:

        F_drag = C (U - u_p),   Re = eps rho_g |U - u_p| d/mu_g

    with U the interstitial gas velocity.  The mixture exchange coefficient
    is beta = C (1 - eps)/V_p.

    The family lives in namespace Foam::cfdDem, so that this library and
    twoPhaseEulerFoam's interfacial models (Foam::dragModel,
    Foam::dragModels::...) can be loaded into one process.

Usage
    constant/couplingProperties:
    \verbatim
    dragModel   GidaspowErgunWenYu;     // | DiFelice | Beetstra
    \endverbatim

SourceFiles
    dragModel.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_dragModel_H
#define vibroBed_cfdDem_dragModel_H

#include "dictionary.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"
#include "scalar.H"

namespace Foam
{
namespace cfdDem
{

class dragModel
{
protected:

    //- The coupling dictionary
    const dictionary& dict_;


public:

    //- Runtime type information
    TypeName("dragModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        dragModel,
        dictionary,
        (const dictionary& dict),
        (dict)
    );


    // Constructors

        explicit dragModel(const dictionary& dict)
        :
            dict_(dict)
        {}


    // Selectors

        //- Select the entry dragModel of dict
        static autoPtr<dragModel> New(const dictionary& dict);


    //- Destructor
    virtual ~dragModel() = default;


    // Member Functions

        //- Per-particle drag coefficient [kg/s]
        //  eps void fraction, d particle diameter [m], magUr slip speed
        //  [m/s], rho gas density [kg/m^3], mu gas dynamic viscosity [Pa s]
        virtual scalar coeff
        (
            const scalar eps,
            const scalar d,
            const scalar magUr,
            const scalar rho,
            const scalar mu
        ) const = 0;

        //- Mixture exchange coefficient beta [kg/m^3/s]
        scalar beta
        (
            const scalar eps,
            const scalar d,
            const scalar magUr,
            const scalar rho,
            const scalar mu
        ) const;
};

} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //
