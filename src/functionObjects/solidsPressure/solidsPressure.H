/*---------------------------------------------------------------------------*\
    vibroBed: solidsPressure function object - kinetic-theory and frictional
    particle pressure of a two-fluid (twoPhaseEulerFoam family) run
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::functionObjects::solidsPressure

Description
    At every write event of the function object, evaluates from the current
    fields of the particle phase <phase> (kineticTheory particle stresses)

      pKin.<phase>   kinetic (collisional + streaming) particle pressure [Pa]
                     p_kin = Theta granularPressureCoeff(alpha, g0, rho, e),
                     for the Lun model rho alpha Theta (1 + 2 (1 + e) alpha g0)
      pFric.<phase>  frictional pressure P_f [Pa] of the case's
                     frictionalStressModel at the current alpha, grad(U)
                     and Theta
      ps.<phase>     their sum p_s = p_kin + P_f [Pa]

    and keeps them in the mesh's object registry, so that a vtkWrite listed
    after this function object with the same write control includes them
    (fields (alpha.particles Theta.particles pKin.particles ...)).  At the
    run's output times (writeTime) they are also written to the time
    directory, next to alpha; between output times no time directory is
    created.  Nothing is computed between write events.

    alpha is clipped at 0 as kineticTheory does; g0 is the case's
    radialModel evaluated with alphaMinFriction and alphaMax (SinclairJackson:
    g0 = 1/(1 - (min(alpha, alphaMinFriction)/alphaMax)^(1/3))).  The radial,
    granular-pressure and frictional models are selected from the phase's
    kineticTheoryCoeffs (constant/turbulenceProperties.<phase>) once, at the
    first write event, with the coefficients the run uses; Theta is the
    registered field Theta.<phase> of the kinetic theory.

    The solver uses only dp/dalpha (pPrime) of these pressures; the fields
    written here are diagnostics.

Usage
    \verbatim
    solidsPressure
    {
        type            solidsPressure;
        libs            ("libvibroBedFunctionObjects.so");
        phase           particles;          // optional, default particles
        writeControl    adjustableRunTime;  // as the vtkWrite of the frames
        writeInterval   0.01;
    }
    \endverbatim
    The phase must use RASModel kineticTheory; anything else stops with a
    FatalIOError naming the entry.  A frictionalStressModel of
    libvibroBedFrictionalStressModels needs that library in the
    controlDict's libs, as for the run itself.

SourceFiles
    solidsPressure.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_functionObjects_solidsPressure_H
#define vibroBed_functionObjects_solidsPressure_H

#include "fvMeshFunctionObject.H"
#include "volFieldsFwd.H"
#include "dimensionedScalar.H"
#include "autoPtr.H"

namespace Foam
{

class phaseModel;

namespace kineticTheoryModels
{
    class radialModel;
    class granularPressureModel;
    class frictionalStressModel;
}

namespace functionObjects
{

class solidsPressure
:
    public fvMeshFunctionObject
{
    // Settings

        //- Name of the particle phase
        word phaseName_;


    // Models, selected at the first write event

        autoPtr<kineticTheoryModels::radialModel> radial_;
        autoPtr<kineticTheoryModels::granularPressureModel> granular_;
        autoPtr<kineticTheoryModels::frictionalStressModel> friction_;

        dimensionedScalar e_;
        dimensionedScalar alphaMax_;
        dimensionedScalar alphaMinFriction_;


    // Private member functions

        //- The particle phase from the registry
        const phaseModel& phase() const;

        //- Select the models from the phase's kineticTheoryCoeffs
        void selectModels();

        //- Store (or update) a registered field of the given name
        void storeField(const word& name, const volScalarField& value);


public:

    TypeName("solidsPressure");

    solidsPressure
    (
        const word& name,
        const Time& runTime,
        const dictionary& dict
    );

    solidsPressure(const solidsPressure&) = delete;
    void operator=(const solidsPressure&) = delete;

    virtual ~solidsPressure();

    virtual bool read(const dictionary& dict);

    //- Nothing to do between writes
    virtual bool execute();

    //- Evaluate the pressures, register them, write them at output times
    virtual bool write();
};

} // End namespace functionObjects
} // End namespace Foam

#endif
