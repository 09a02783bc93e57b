/*---------------------------------------------------------------------------*\
    vibroBed: unit test of the CFD-DEM coupling's model families next to
              twoPhaseEulerFoam's interfacial models in one process
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Application
    testCfdDemModels

Description
    Links libvibroBedCfdDemCoupling and
    libcompressibleEulerianInterfacialModels (which defines Foam::dragModel
    and Foam::dragModels::GidaspowErgunWenYu, the interfacial drag of
    twoPhaseEulerFoam) into one executable and asserts that
      - the two drag families are different classes with their own
        run-time selection tables: Foam::cfdDem::dragModel holds exactly
        Beetstra, DiFelice and GidaspowErgunWenYu, the upstream table holds
        its own models (GidaspowErgunWenYu, SchillerNaumann, WenYu, ...) and
        none of the coupling's;
      - Foam::cfdDem::voidFractionModel holds exactly centre and divided;
      - every coupling drag law selected by its dictionary keyword returns
        the per-particle coefficient of its published formula, evaluated
        here in an independent form (beta or the drag force, then C).
    Exit code = number of failed checks.

Usage
    testCfdDemModels

\*---------------------------------------------------------------------------*/

#include "argList.H"
#include "IStringStream.H"
#include "mathematicalConstants.H"

// the coupling's families (src/cfdDemCoupling/lnInclude)
#include "dragModel.H"
#include "voidFractionModel.H"

// twoPhaseEulerFoam's interfacial drag family, by its path below
// $(TPEF)/interfacialModels so that the two dragModel.H stay apart
#include "dragModels/dragModel/dragModel.H"

using namespace Foam;
using constant::mathematical::pi;

static label nFail = 0;
static label nPass = 0;

static void check(const bool ok, const std::string& what)
{
    if (ok)
    {
        ++nPass;
    }
    else
    {
        ++nFail;
        Info<< "FAIL: " << what.c_str() << endl;
    }
}

static void close
(
    const std::string& what,
    const scalar got,
    const scalar want,
    const scalar tol
)
{
    const bool ok = mag(got - want) <= tol*mag(want);
    if (!ok)
    {
        Info<< "FAIL: " << what.c_str() << " got " << got << " want "
            << want << endl;
    }
    ok ? ++nPass : ++nFail;
}

// beta [kg/m^3/s] of Gidaspow (Ergun below eps = 0.8, Wen-Yu above)
static scalar betaGidaspow
(
    const scalar eps, const scalar d, const scalar Ur,
    const scalar rho, const scalar mu
)
{
    if (eps < 0.8)
    {
        return
            150*sqr(1 - eps)*mu/(eps*sqr(d)) + 1.75*(1 - eps)*rho*Ur/d;
    }
    const scalar Re = eps*rho*Ur*d/mu;
    const scalar Cd =
        Re < 1000 ? 24/Re*(1 + 0.15*std::pow(Re, 0.687)) : 0.44;
    return 0.75*Cd*eps*(1 - eps)*rho*Ur/d*std::pow(eps, -2.65);
}

// |F|/|Ur| of Di Felice
static scalar CDiFelice
(
    const scalar eps, const scalar d, const scalar Ur,
    const scalar rho, const scalar mu
)
{
    const scalar Re = eps*rho*Ur*d/mu;
    const scalar Cd = sqr(0.63 + 4.8/std::sqrt(Re));
    const scalar chi = 3.7 - 0.65*std::exp(-sqr(1.5 - std::log10(Re))/2);
    const scalar F =
        0.5*Cd*rho*pi*sqr(d)/4*sqr(eps)*sqr(Ur)*std::pow(eps, -chi);
    return F/Ur;
}

// 3 pi mu d eps F of Beetstra et al.
static scalar CBeetstra
(
    const scalar eps, const scalar d, const scalar Ur,
    const scalar rho, const scalar mu
)
{
    const scalar phi = 1 - eps;
    const scalar Re = eps*rho*Ur*d/mu;
    const scalar F =
        10*phi/sqr(eps) + sqr(eps)*(1 + 1.5*std::sqrt(phi))
      + 0.413*Re/(24*sqr(eps))
       *(1/eps + 3*phi*eps + 8.4*std::pow(Re, -0.343))
       /(1 + std::pow(10.0, 3*phi)*std::pow(Re, -(1 + 4*phi)/2));
    return 3*pi*mu*d*eps*F;
}


int main(int argc, char *argv[])
{
    argList::noParallel();
    argList::noBanner();
    argList args(argc, argv, false, false, false);

    // two classes, two tables
    const wordList ours
    (
        cfdDem::dragModel::dictionaryConstructorTablePtr_->sortedToc()
    );
    const wordList upstream
    (
        dragModel::dictionaryConstructorTablePtr_->sortedToc()
    );
    Info<< "Foam::cfdDem::dragModel table: " << ours << nl
        << "Foam::dragModel table:         " << upstream << endl;

    check
    (
        static_cast<const void*>
        (
            cfdDem::dragModel::dictionaryConstructorTablePtr_
        )
     != static_cast<const void*>(dragModel::dictionaryConstructorTablePtr_),
        "two drag tables"
    );
    check
    (
        &cfdDem::dragModel::typeName != &dragModel::typeName,
        "two typeNames"
    );
    check
    (
        ours == wordList({"Beetstra", "DiFelice", "GidaspowErgunWenYu"}),
        "coupling drag table holds its three laws only"
    );
    const wordList upstreamLaws
    (
        {"GidaspowErgunWenYu", "SchillerNaumann", "WenYu"}
    );
    for (const word& name : upstreamLaws)
    {
        check
        (
            dragModel::dictionaryConstructorTablePtr_->found(name),
            "upstream drag table holds " + name
        );
    }
    for (const word& name : wordList({"Beetstra", "DiFelice"}))
    {
        check
        (
            !dragModel::dictionaryConstructorTablePtr_->found(name),
            "upstream drag table does not hold " + name
        );
    }
    check
    (
        cfdDem::voidFractionModel::dictionaryConstructorTablePtr_->sortedToc()
     == wordList({"centre", "divided"}),
        "void-fraction table holds centre and divided"
    );

    // each coupling law, selected by its keyword, against its formula
    const scalar rho = 1.2, mu = 1.8e-5;
    const scalar d[] = {60e-6, 1e-3};
    const scalar epsilon[] = {0.45, 0.7, 0.85, 0.99};
    const scalar Ur[] = {0.01, 0.3, 5.0};
    for (const word& law : ours)
    {
        IStringStream is("dragModel " + law + ";");
        const dictionary dict(is);
        autoPtr<cfdDem::dragModel> model(cfdDem::dragModel::New(dict));
        check(model->type() == law, "selected " + law);
        for (const scalar di : d)
        {
            const scalar Vp = pi/6*pow3(di);
            for (const scalar eps : epsilon)
            {
                for (const scalar u : Ur)
                {
                    scalar want = 0;
                    if (law == "GidaspowErgunWenYu")
                    {
                        want =
                            betaGidaspow(eps, di, u, rho, mu)*Vp/(1 - eps);
                    }
                    else if (law == "DiFelice")
                    {
                        want = CDiFelice(eps, di, u, rho, mu);
                    }
                    else
                    {
                        want = CBeetstra(eps, di, u, rho, mu);
                    }
                    const scalar got = model->coeff(eps, di, u, rho, mu);
                    close(law + " C", got, want, 1e-12);
                    close
                    (
                        law + " beta",
                        model->beta(eps, di, u, rho, mu),
                        want*(1 - eps)/Vp,
                        1e-12
                    );
                }
            }
        }
    }

    Info<< "testCfdDemModels: " << nPass << " passed, " << nFail
        << " failed" << endl;

    return nFail;
}


// ************************************************************************* //
