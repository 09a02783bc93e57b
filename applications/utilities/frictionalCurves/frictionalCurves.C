/*---------------------------------------------------------------------------*\
    vibroBed: frictionalCurves - write the frictional pressure, its
              derivative and the frictional viscosity of any frictional-stress
              model against the solids fraction, as CSV.
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Application
    frictionalCurves

Description
    Evaluates a twoPhaseEulerFoam frictionalStressModel (the vibroBed models
    GuoBoyce, SrivastavaSundaresan, SchaefferAlphaMax or the upstream
    JohnsonJackson, Schaeffer, JohnsonJacksonSchaeffer) over a range of
    solids fractions at a prescribed shear rate gammaDot = sqrt(2 S:S),
    divergence div(U), granular temperature Theta, particle diameter d and
    density rho.  The model is called through the same interface and with
    the same arguments kineticTheory uses, on a scratch one-row mesh whose
    cells carry the alpha values (velocity U = G & x with
    G = gammaDot e_x e_y + div(U)/3 I).

    Output CSV: '#' metadata lines (model, gammaDot, divU, Theta, d, rho,
    alphaMax, alphaMinFriction, phi, dict), then the header
    alpha,Pc,Pf,PfPrime,nuf,muf  (SI; nuf kinematic [m^2/s] as kineticTheory
    receives it, muf = rho alpha nuf [Pa s]; Pc = Pf for models without a
    separate critical-state pressure).

Usage
    \verbatim
    frictionalCurves -model GuoBoyce -gammaDot 10 -output GuoBoyce_10.csv
    frictionalCurves -dict constant/turbulenceProperties.particles \
        -alphaRange '(0.5 0.64)' -nPoints 281 -Theta 1e-4
    \endverbatim
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "frictionalProbeCase.H"
#include "vibroBedFrictionalStress.H"
#include "OSspecific.H"

using namespace Foam;
using namespace Foam::kineticTheoryModels;

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Write P_c, P_f, dP_f/dalpha, nu_f and mu_f of a frictional-stress"
        " model against alpha as CSV (vibroBed, Fig. 6G of the PNAS paper)"
    );
    argList::noParallel();
    argList::noBanner();

    argList::addOption
    (
        "model", "name",
        "frictional stress model, any in the selection table"
        " (default: frictionalStressModel of the dictionary, GuoBoyce)"
    );
    argList::addOption
    (
        "dict", "file",
        "kineticTheoryCoeffs-style dictionary, or a "
        "turbulenceProperties.<phase>"
        " file (default: built-in default coefficients for all models)"
    );
    argList::addOption("alphaMax", "value", "override alphaMax");
    argList::addOption
    (
        "alphaMinFriction", "value", "override alphaMinFriction"
    );
    argList::addOption
    (
        "phi", "deg", "override the friction angle phi in <model>Coeffs"
    );
    argList::addOption
    (
        "alphaRange", "(min max)", "solids-fraction range (default (0.45 0.66))"
    );
    argList::addOption("nPoints", "N", "number of alpha values (default 421)");
    argList::addOption
    (
        "gammaDot", "1/s", "shear rate sqrt(2 S:S) (default 1)"
    );
    argList::addOption("divU", "1/s", "div(U) of the solids (default 0)");
    argList::addOption
    (
        "Theta", "m2/s2", "granular temperature (default 0)"
    );
    argList::addOption("d", "m", "particle diameter (default 238e-6)");
    argList::addOption("rho", "kg/m3", "particle density (default 2500)");
    argList::addOption
    (
        "output", "file", "CSV file to write (default frictionalCurves.csv)"
    );
    argList::addOption
    (
        "workDir", "dir",
        "scratch case directory (default /tmp/frictionalCurves-<pid>)"
    );
    argList::addBoolOption("keepWorkDir", "do not remove the scratch case");

    argList args(argc, argv);

    // Model dictionary
    dictionary modelDict
    (
        args.found("dict")
      ? vibroBed::frictionalProbeCase::readModelDict(args.get<fileName>("dict"))
      : vibroBed::frictionalProbeCase::defaultModelDict()
    );

    if (args.found("model"))
    {
        modelDict.set("frictionalStressModel", args.get<word>("model"));
    }
    if (args.found("alphaMax"))
    {
        modelDict.set("alphaMax", args.get<scalar>("alphaMax"));
    }
    if (args.found("alphaMinFriction"))
    {
        modelDict.set("alphaMinFriction", args.get<scalar>("alphaMinFriction"));
    }

    const word modelName(modelDict.get<word>("frictionalStressModel"));

    if (args.found("phi"))
    {
        modelDict.subDictOrAdd(modelName + "Coeffs")
            .set("phi", args.get<scalar>("phi"));
    }

    const scalar alphaMax = modelDict.get<scalar>("alphaMax");
    const scalar alphaMinFriction = modelDict.get<scalar>("alphaMinFriction");

    const Pair<scalar> range
    (
        args.getOrDefault<Pair<scalar>>("alphaRange", Pair<scalar>(0.45, 0.66))
    );
    const label nPoints = args.getOrDefault<label>("nPoints", 421);
    const scalar gammaDot = args.getOrDefault<scalar>("gammaDot", 1);
    const scalar divU = args.getOrDefault<scalar>("divU", 0);
    const scalar Theta = args.getOrDefault<scalar>("Theta", 0);
    const scalar d = args.getOrDefault<scalar>("d", 238e-6);
    const scalar rho = args.getOrDefault<scalar>("rho", 2500);
    const fileName output
    (
        args.getOrDefault<fileName>("output", "frictionalCurves.csv")
    );
    const fileName workDir
    (
        args.getOrDefault<fileName>
        (
            "workDir", "/tmp/frictionalCurves-" + Foam::name(pid())
        )
    );

    if (nPoints < 2 || !(range.second() > range.first()))
    {
        FatalErrorInFunction
            << "need nPoints >= 2 and alphaRange (min max) with max > min"
            << exit(FatalError);
    }
    if (gammaDot < 0 || Theta < 0)
    {
        FatalErrorInFunction
            << "gammaDot and Theta must be >= 0" << exit(FatalError);
    }

    scalarField alphas(nPoints);
    forAll(alphas, i)
    {
        alphas[i] =
            range.first() + (range.second() - range.first())*i/(nPoints - 1);
    }

    // Velocity gradient with the requested shear rate and divergence
    tensor G(tensor::zero);
    G.xy() = gammaDot;
    G.xx() = G.yy() = G.zz() = divU/3;

    // Scratch case with a real phaseModel
    vibroBed::frictionalProbeCase probe(workDir, nPoints, d, rho);
    probe.setAlpha(alphas);
    probe.setGradU(G);
    probe.setTheta(Theta);

    const phaseModel& phase = probe.particles();

    autoPtr<frictionalStressModel> model
    (
        frictionalStressModel::New(modelDict)
    );

    const dimensionedScalar aMax("alphaMax", dimless, alphaMax);
    const dimensionedScalar aMinf
    (
        "alphaMinFriction", dimless, alphaMinFriction
    );

    // The calls kineticTheory makes
    const volScalarField pf(model->frictionalPressure(phase, aMinf, aMax));
    const volScalarField pfPrime
    (
        model->frictionalPressurePrime(phase, aMinf, aMax)
    );
    const volSymmTensorField D(symm(fvc::grad(phase.U())));
    const volScalarField nuf
    (
        model->nu(phase, aMinf, aMax, pf/phase.rho(), D)
    );

    const auto* ownModel =
        dynamic_cast<const frictionalStressModels::vibroBedFrictionalStress*>
        (
            model.get()
        );
    const volScalarField Pc
    (
        ownModel ? ownModel->criticalPressure(phase, aMinf, aMax)() : pf
    );

    const scalar phiDeg =
        modelDict.optionalSubDict(modelName + "Coeffs")
       .getOrDefault<scalar>("phi", -1);

    OFstream os(output);
    os.precision(12);
    os  << "# tool: frictionalCurves (vibroBed)" << nl
        << "# model: " << modelName << nl
        << "# gammaDot: " << gammaDot << nl
        << "# divU: " << divU << nl
        << "# Theta: " << Theta << nl
        << "# d: " << d << nl
        << "# rho: " << rho << nl
        << "# alphaMax: " << alphaMax << nl
        << "# alphaMinFriction: " << alphaMinFriction << nl
        << "# phi: " << phiDeg << nl
        << "# dict: " << modelDict.name().c_str() << nl
        << "# units: alpha [-], Pc Pf PfPrime [Pa], nuf [m2/s], muf [Pa s]"
        << nl
        << "alpha,Pc,Pf,PfPrime,nuf,muf" << nl;

    const volScalarField& alpha = phase;
    forAll(alpha, celli)
    {
        const scalar rhoi = phase.rho()[celli];
        os  << alpha[celli] << ',' << Pc[celli] << ',' << pf[celli] << ','
            << pfPrime[celli] << ',' << nuf[celli] << ','
            << rhoi*alpha[celli]*nuf[celli] << nl;
    }

    Info<< "frictionalCurves: wrote " << nPoints << " rows for " << modelName
        << " to " << output << endl;

    if (!args.found("keepWorkDir"))
    {
        rmDir(workDir);
    }

    return 0;
}
