/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     dragModel.H
    Purpose:  Run-time-selectable gas-particle drag law for the CFD-DEM
              coupling.
    License:  GPL-3.0-or-later

Description
    A drag law returns the per-particle coefficient C [kg/s] of one physical
    particle of diameter d in gas of void fraction eps: F_drag = C (U - u_p),
    with U the interstitial gas velocity, Re = eps rho_g |U - u_p| d / mu_g.
    The mixture exchange coefficient is beta = C (1 - eps)/V_p.

Usage
    In constant/couplingProperties:
    \verbatim
    dragModel   GidaspowErgunWenYu;     // | DiFelice | Beetstra
    \endverbatim
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_dragModel_H
#define vibroBed_dragModel_H

#include "dictionary.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"
#include "scalar.H"

namespace Foam
{

class dragModel
{
protected:

    const dictionary& dict_;

public:

    TypeName("dragModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        dragModel,
        dictionary,
        (const dictionary& dict),
        (dict)
    );

    explicit dragModel(const dictionary& dict) : dict_(dict) {}

    static autoPtr<dragModel> New(const dictionary& dict);

    virtual ~dragModel() = default;

    //- Per-particle drag coefficient [kg/s]
    //  eps void fraction, d particle diameter [m], magUr slip speed [m/s],
    //  rho gas density [kg/m^3], mu gas dynamic viscosity [Pa s]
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

} // End namespace Foam

#endif
