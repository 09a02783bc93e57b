/*---------------------------------------------------------------------------*\
    vibroBed: testFrictionalStressModels - unit-test application for the
              frictional-stress models.
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Application
    testFrictionalStressModels

Description
    Builds a row of cells with a real twoPhaseEulerFoam phaseModel, sets
    alpha.particles cell by cell (-alphas), U.particles = G & x (-gradU, the
    tensor G_ij = du_i/dx_j), Theta.particles (-Theta, or none with
    -noTheta), d and rho, selects a frictional model from a dictionary
    (-dict, or the built-in defaults) and calls it as kineticTheory does.

    -oddEven '(ax ay az)' adds an odd-even (checkerboard) mode to U.particles:
    a (-1)^i in cell i, and on every boundary face the mode of its cell.  A
    cell-centred gradient does not see it in the interior cells (their
    central difference cancels); the models' strainRate faceAveraged does.

    Writes one CSV row per cell (-output) with the state (from the
    cell-centred strain rate) and P_c, P_f, P_f', nu_f, mu_f and P_f at
    alpha +- h (for finite differences), and asserts:
      - fvc::grad(U) equals G^T in every cell (the state is what was asked;
        with -oddEven in the interior cells only, the two end cells see the
        mode through their boundary face);
      - all values finite, P_f >= 0, nu_f >= 0;
      - for vibroBed models: nu through the kineticTheory path (pf/rho, D)
        equals the model's own pointwise viscosity (not with -oddEven: the
        face-averaged strain rate is then another state), and mu_f <= muMax;
      - P_f' matches the central difference of P_f wherever the stencil
        does not straddle alphaMinFriction, alphaMax - delta or alphaMax.
    Exits 1 with "FAILED" lines when an assertion fails, 0 and "PASSED"
    otherwise.  Bad model dictionaries stop in the model with FatalIOError.

Usage
    \verbatim
    testFrictionalStressModels -model GuoBoyce -alphas '(0.55 0.6 0.625)' \
        -gradU '(0.1 10 0  0 0.1 0  0 0 0.1)' -Theta 1e-4 -output out.csv
    testFrictionalStressModels -model GuoBoyce -dict faceAveragedDict \
        -alphas '(0.55 0.58 0.6 0.6 0.58 0.55)' -oddEven '(0 0.1 0)' -Theta 1e-4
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
    argList::addNote("Unit tests of the vibroBed frictional-stress models");
    argList::noParallel();
    argList::noBanner();

    argList::addOption("model", "name", "frictional stress model");
    argList::addOption
    (
        "dict", "file",
        "kineticTheoryCoeffs-style model dictionary (default: built-in)"
    );
    argList::addOption("alphas", "(a0 a1 ..)", "alpha of each cell");
    argList::addOption
    (
        "gradU", "(xx xy xz yx yy yz zx zy zz)", "G_ij = du_i/dx_j [1/s]"
    );
    argList::addOption
    (
        "oddEven", "(ax ay az)",
        "add the checkerboard mode a (-1)^i to U.particles [m/s]"
    );
    argList::addOption("Theta", "m2/s2", "granular temperature (default 0)");
    argList::addBoolOption("noTheta", "do not register Theta.particles");
    argList::addOption("d", "m", "particle diameter (default 238e-6)");
    argList::addOption("rho", "kg/m3", "particle density (default 2500)");
    argList::addOption("h", "value", "finite-difference step (default 1e-7)");
    argList::addOption
    (
        "fdTol", "value", "relative tolerance of the P_f' check (default 1e-4)"
    );
    argList::addOption("output", "file", "CSV output (default test.csv)");
    argList::addOption("workDir", "dir", "scratch case directory");

    argList args(argc, argv);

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

    const scalarField alphas
    (
        args.getOrDefault<scalarList>("alphas", scalarList({0.55, 0.6, 0.62}))
    );
    const scalarList g
    (
        args.getOrDefault<scalarList>("gradU", scalarList(9, Zero))
    );
    if (g.size() != 9 || alphas.empty())
    {
        FatalErrorInFunction
            << "-gradU needs 9 components and -alphas at least one value"
            << exit(FatalError);
    }
    const tensor G(g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8]);

    const scalar Theta = args.getOrDefault<scalar>("Theta", 0);
    const scalar d = args.getOrDefault<scalar>("d", 238e-6);
    const scalar rho = args.getOrDefault<scalar>("rho", 2500);
    const scalar h = args.getOrDefault<scalar>("h", 1e-7);
    const scalar fdTol = args.getOrDefault<scalar>("fdTol", 1e-4);
    const fileName output(args.getOrDefault<fileName>("output", "test.csv"));
    const fileName workDir
    (
        args.getOrDefault<fileName>
        (
            "workDir", "/tmp/testFrictionalStressModels-" + Foam::name(pid())
        )
    );

    vibroBed::frictionalProbeCase probe(workDir, alphas.size(), d, rho);
    probe.setAlpha(alphas);
    probe.setGradU(G);
    const bool oddEven = args.found("oddEven");
    if (oddEven)
    {
        const vector amp(args.get<vector>("oddEven"));
        volVectorField& U = probe.particles().U();
        vectorField mode(U.size());
        forAll(mode, celli)
        {
            mode[celli] = (celli % 2 ? -1 : 1)*amp;
        }
        U.primitiveFieldRef() += mode;
        forAll(U.boundaryField(), patchi)
        {
            fvPatchVectorField& Up = U.boundaryFieldRef()[patchi];
            Up == Up + vectorField(mode, Up.patch().faceCells());
        }
    }
    if (!args.found("noTheta"))
    {
        probe.setTheta(Theta);
    }

    const phaseModel& phase = probe.particles();

    // Model construction (bad dictionaries stop here)
    autoPtr<frictionalStressModel> model
    (
        frictionalStressModel::New(modelDict)
    );

    const word modelName(modelDict.get<word>("frictionalStressModel"));
    const dictionary& coeffs = modelDict.optionalSubDict(modelName + "Coeffs");
    const scalar delta = coeffs.getOrDefault<scalar>("delta", 0.01);
    const scalar muMax = coeffs.getOrDefault<scalar>("muMax", 100);

    const dimensionedScalar aMax
    (
        "alphaMax", dimless, modelDict.get<scalar>("alphaMax")
    );
    const dimensionedScalar aMinf
    (
        "alphaMinFriction", dimless, modelDict.get<scalar>("alphaMinFriction")
    );

    // Calls as kineticTheory makes them
    const volScalarField pf(model->frictionalPressure(phase, aMinf, aMax));
    const volScalarField pfPrime
    (
        model->frictionalPressurePrime(phase, aMinf, aMax)
    );
    const volTensorField gradU(fvc::grad(phase.U()));
    const volSymmTensorField D(symm(gradU));
    const volScalarField nuf
    (
        model->nu(phase, aMinf, aMax, pf/phase.rho(), D)
    );

    const auto* own =
        dynamic_cast<const frictionalStressModels::vibroBedFrictionalStress*>
        (
            model.get()
        );
    const volScalarField Pc
    (
        own ? own->criticalPressure(phase, aMinf, aMax)() : pf
    );

    // P_f at alpha +- h
    probe.setAlpha(alphas + h);
    const scalarField pfPlus
    (
        model->frictionalPressure(phase, aMinf, aMax)().primitiveField()
    );
    probe.setAlpha(alphas - h);
    const scalarField pfMinus
    (
        model->frictionalPressure(phase, aMinf, aMax)().primitiveField()
    );
    probe.setAlpha(alphas);

    label nFailed = 0;
    auto fail = [&nFailed](const label celli, const std::string& what)
    {
        Info<< "FAILED cell " << celli << ": " << what.c_str() << endl;
        ++nFailed;
    };

    OFstream os(output);
    os.precision(17);
    os  << "# model: " << modelName << nl
        << "alpha,divU,SS,gammaDot,Theta,d,rho,Pc,Pf,PfPrime,nuf,muf,"
        << "PfPlus,PfMinus,h" << nl;

    const scalarField& ThetaCells =
        phase.mesh().foundObject<volScalarField>("Theta.particles")
      ? phase.mesh().lookupObject<volScalarField>("Theta.particles")
            .primitiveField()
      : scalarField(alphas.size(), Zero);

    forAll(alphas, celli)
    {
        const scalar a = alphas[celli];
        const scalar rhoi = phase.rho()[celli];
        const scalar di = phase.d()().primitiveField()[celli];


        const auto s =
            frictionalStressModels::vibroBedFrictionalStress::makeState
            (
                a, D[celli], ThetaCells[celli], di, rhoi
            );

        // 1. gradient is what was asked (the mode is invisible inside)
        const bool endCell = celli == 0 || celli == alphas.size() - 1;
        const tensor err = gradU[celli] - G.T();
        if ((!oddEven || !endCell) && mag(err) > 1e-9*max(mag(G), scalar(1)))
        {
            fail(celli, "grad(U) differs from G^T");
        }

        // 2. finite and signed
        const scalar vals[] =
            {Pc[celli], pf[celli], pfPrime[celli], nuf[celli]};
        for (const scalar v : vals)
        {
            if (!std::isfinite(v))
            {
                fail(celli, "non-finite value");
            }
        }
        if (pf[celli] < 0 || nuf[celli] < 0)
        {
            fail(celli, "negative P_f or nu_f");
        }

        // 3. viscosity path and cap (vibroBed models)
        const scalar muf = rhoi*a*nuf[celli];
        if (own && !oddEven)
        {
            const auto v = own->evaluate(s, aMinf.value(), aMax.value());
            const scalar nuOwn = v.mu/(rhoi*max(a, SMALL));
            if (mag(nuOwn - nuf[celli]) > 1e-10*max(mag(nuOwn), VSMALL))
            {
                fail(celli, "nu(pf/rho, D) differs from pointwise mu/(rho alpha)");
            }
            if (mag(v.Pf - pf[celli]) > 1e-12*max(mag(v.Pf), VSMALL))
            {
                fail(celli, "field P_f differs from pointwise P_f");
            }
        }
        if (own && muf > muMax*(1 + 1e-12))
        {
            fail(celli, "mu_f above muMax");
        }

        // 4. P_f' against a central difference away from branch points
        const scalar branches[] =
            {aMinf.value(), aMax.value() - delta, aMax.value()};
        bool straddles = false;
        for (const scalar b : branches)
        {
            if (mag(a - b) <= 2*h)
            {
                straddles = true;
            }
        }
        if (!straddles)
        {
            const scalar fd = (pfPlus[celli] - pfMinus[celli])/(2*h);
            const scalar scale = max(mag(pfPrime[celli]), mag(fd));
            if (mag(fd - pfPrime[celli]) > fdTol*scale + 1e-12)
            {
                fail
                (
                    celli,
                    "P_f' = " + Foam::name(pfPrime[celli])
                  + " but central difference = " + Foam::name(fd)
                );
            }
        }

        os  << a << ',' << s.divU << ',' << s.SS << ',' << s.gammaDot << ','
            << ThetaCells[celli] << ',' << di << ',' << rhoi << ','
            << Pc[celli] << ',' << pf[celli] << ',' << pfPrime[celli] << ','
            << nuf[celli] << ',' << muf << ',' << pfPlus[celli] << ','
            << pfMinus[celli] << ',' << h << nl;
    }

    rmDir(workDir);

    if (nFailed)
    {
        Info<< "FAILED: " << nFailed << " assertion(s)" << endl;
        return 1;
    }

    Info<< "PASSED: " << alphas.size() << " cells, model " << modelName
        << endl;
    return 0;
}
