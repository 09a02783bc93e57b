/*---------------------------------------------------------------------------*\
    vibroBed: common base of the vibroBed frictional-stress models.
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "vibroBedFrictionalStress.H"
#include "fvcGrad.H"
#include "fvcSnGrad.H"
#include "fvcAverage.H"
#include "surfaceInterpolate.H"
#include "unitConversion.H"
#include "mathematicalConstants.H"
#include "coeffRange.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

const Foam::scalar
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
rateMin = 1e-12;


// * * * * * * * * * * * * Protected Member Functions  * * * * * * * * * * * //

Foam::scalar
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
readChecked
(
    const dictionary& dict,
    const word& key,
    const scalar lower,
    const scalar upper,
    const bool required,
    const scalar deflt
)
{
    // the shared vibroBed coefficient reader (src/include/coeffRange.H);
    // an upper bound of VGREAT means none
    const coeffRange range
    (
        upper < VGREAT
      ? coeffRange::between(lower, upper)
      : coeffRange::above(lower)
    );

    return
        required
      ? readCheckedCoeff<scalar>(dict, key, range)
      : readCheckedCoeff<scalar>(dict, key, range, deflt);
}


void
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
readCommon()
{
    // The dilatancy exponent n = sqrt(3)/(2 sin(phi)) must exceed 1
    const scalar phiDeg =
        readChecked(coeffDict_, "phi", 0, dilatant_ ? 60 : 90, true, 0);

    phi_ = degToRad(phiDeg);

    nCompaction_ =
        dilatant_
      ? readChecked(coeffDict_, "nCompaction", 1, VGREAT, false, 1.03)
      : 1.03;

    muMax_ = dimensionedScalar
    (
        "muMax",
        dimDynamicViscosity,
        readChecked(coeffDict_, "muMax", 0, VGREAT, false, 100)
    );

    const word rate
    (
        coeffDict_.getOrDefault<word>("strainRate", "cellCentred")
    );
    if (rate == "cellCentred")
    {
        faceAveragedStrainRate_ = false;
    }
    else if (rate == "faceAveraged")
    {
        faceAveragedStrainRate_ = true;
    }
    else
    {
        FatalIOErrorInFunction(coeffDict_)
            << "Entry 'strainRate' = " << rate << " in dictionary "
            << coeffDict_.name() << " is not known; valid choices are"
            << " cellCentred (default) and faceAveraged" << nl
            << exit(FatalIOError);
    }
}


Foam::tmp<Foam::volSymmTensorField>
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
faceAveragedD
(
    const volVectorField& U,
    const volTensorField& gradU,
    const volSymmTensorField& Dcell
)
{
    const fvMesh& mesh = U.mesh();

    // Face gradient: interpolated cell gradient, normal part made compact
    const surfaceVectorField nf(mesh.Sf()/mesh.magSf());
    surfaceTensorField gradUf(fvc::interpolate(gradU));
    gradUf += nf*(fvc::snGrad(U) - (nf & gradUf));

    const surfaceSymmTensorField Sf(dev(symm(gradUf)));
    const volScalarField SSface(fvc::average(Sf && Sf));

    // Rebuild a tensor with the cell trace and the face-averaged S:S: keep
    // the cell deviator's direction where it has one, a pure shear else
    tmp<volSymmTensorField> tD(new volSymmTensorField("Dface", Dcell));
    volSymmTensorField& D = tD.ref();
    const symmTensor shear(0, sqrt(0.5), 0, 0, 0, 0);

    symmTensorField& Di = D.primitiveFieldRef();
    const scalarField& SSi = SSface.primitiveField();
    forAll(Di, i)
    {
        const symmTensor S(dev(Dcell[i]));
        const scalar SScell = S && S;
        const scalar SSf = max(SSi[i], scalar(0));
        const symmTensor Snew =
            SScell > SMALL*max(SSf, SMALL)
          ? S*sqrt(SSf/SScell)
          : shear*sqrt(SSf);
        Di[i] = Snew + (tr(Dcell[i])/3)*symmTensor::I;
    }

    return tD;
}


void
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
checkAlphaLimits
(
    const scalar alphaMinFriction,
    const scalar alphaMax,
    const dictionary* dictPtr
) const
{
    const bool bad =
        !(alphaMinFriction > 0)
     || !(alphaMax <= 1)
     || !(alphaMax - alphaMinFriction > minAlphaGap());

    if (!bad)
    {
        return;
    }

    if (dictPtr)
    {
        FatalIOErrorInFunction(*dictPtr)
            << "Frictional model " << modelName_ << ": alphaMinFriction ("
            << alphaMinFriction << ") must be > 0 and smaller than alphaMax ("
            << alphaMax << ") by more than " << minAlphaGap()
            << ", alphaMax <= 1; check alphaMinFriction and alphaMax in "
            << dictPtr->name() << nl << exit(FatalIOError);
    }
    else
    {
        FatalErrorInFunction
            << "Frictional model " << modelName_ << ": alphaMinFriction ("
            << alphaMinFriction << ") must be > 0 and smaller than alphaMax ("
            << alphaMax << ") by more than " << minAlphaGap()
            << ", alphaMax <= 1; check alphaMinFriction and alphaMax in "
            << dict_.name() << nl << exit(FatalError);
    }
}


void
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
checkDictAlphaLimits() const
{
    if (dict_.found("alphaMax") && dict_.found("alphaMinFriction"))
    {
        checkAlphaLimits
        (
            dict_.get<scalar>("alphaMinFriction"),
            dict_.get<scalar>("alphaMax"),
            &dict_
        );
    }
}


void
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
evaluateField
(
    const scalarField& alpha,
    const symmTensorField& D,
    const scalarField* ThetaPtr,
    const scalarField& d,
    const scalarField& rho,
    const scalarField* pfKinPtr,
    const scalar alphaMinFriction,
    const scalar alphaMax,
    const quantity q,
    scalarField& result
) const
{
    forAll(alpha, i)
    {
        const state s = makeState
        (
            alpha[i],
            D[i],
            ThetaPtr ? (*ThetaPtr)[i] : 0,
            d[i],
            rho[i]
        );

        if (q == quantity::nu)
        {
            // Viscosity from the pressure kineticTheory hands in (pf/rho)
            bool capped = false;
            const scalar ratio =
                dilatant_ ? dilatancyRatio(s, capped) : scalar(1);
            const scalar Pf = (*pfKinPtr)[i]*s.rho;
            const scalar mu = viscosity(s, Pf, ratio, capped);
            result[i] = mu/(s.rho*max(s.alpha, SMALL));
            continue;
        }

        const values v = evaluate(s, alphaMinFriction, alphaMax);

        switch (q)
        {
            case quantity::Pc:      result[i] = v.Pc;      break;
            case quantity::Pf:      result[i] = v.Pf;      break;
            case quantity::PfPrime: result[i] = v.PfPrime; break;
            default:                result[i] = 0;         break;
        }
    }
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
vibroBedFrictionalStress
(
    const dictionary& dict,
    const word& modelName,
    const bool dilatant
)
:
    frictionalStressModel(dict),
    coeffDict_(dict.optionalSubDict(modelName + "Coeffs")),
    modelName_(modelName),
    dilatant_(dilatant),
    phi_(0),
    nCompaction_(1.03),
    muMax_("muMax", dimDynamicViscosity, 100),
    ThetaWarned_(false),
    faceAveragedStrainRate_(false)
{
    readCommon();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
state
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
makeState
(
    const scalar alpha,
    const symmTensor& D,
    const scalar Theta,
    const scalar d,
    const scalar rho
)
{
    state s;
    s.alpha = alpha;
    s.divU = tr(D);
    s.SS = max((D && D) - sqr(s.divU)/3, scalar(0));
    s.gammaDot = sqrt(2*s.SS);
    s.zeta = sqrt(max(Theta, scalar(0))/sqr(d) + s.SS);
    s.d = d;
    s.rho = rho;
    return s;
}


Foam::scalar
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
dilatancyRatio(const state& s, bool& capped) const
{
    capped = false;

    const scalar sinPhi = sin(phi_);
    const scalar n =
        s.divU >= 0 ? sqrt(3.0)/(2*sinPhi) : nCompaction_;

    const scalar X =
        s.divU/(sqrt(2.0)*n*sinPhi*max(s.zeta, rateMin));

    if (X >= 1)
    {
        return 0;
    }

    const scalar ratio = pow(1 - X, n - 1);
    const scalar ratioMax = pow(n/(n - 1), n - 1);

    if (ratio > ratioMax)
    {
        capped = true;
        return ratioMax;
    }

    return ratio;
}


Foam::scalar
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
viscosity
(
    const state& s,
    const scalar Pf,
    const scalar ratio,
    const bool capped
) const
{
    if (Pf <= 0 || capped)
    {
        return 0;
    }

    const scalar sinPhi = sin(phi_);
    scalar mu = 0;

    if (dilatant_)
    {
        const scalar n =
            s.divU >= 0 ? sqrt(3.0)/(2*sinPhi) : nCompaction_;

        mu =
            sqrt(2.0)*Pf*sinPhi
           *(n - (n - 1)*pow(ratio, 1/(n - 1)))
           /(2*max(s.zeta, rateMin));
    }
    else
    {
        // 2 sqrt(I2D) = sqrt(2 S:S) = gammaDot
        mu = Pf*sinPhi/max(s.gammaDot, rateMin);
    }

    return min(max(mu, scalar(0)), muMax_.value());
}


Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
values
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
evaluate
(
    const state& s,
    const scalar alphaMinFriction,
    const scalar alphaMax
) const
{
    values v;
    criticalPressure(s, alphaMinFriction, alphaMax, v.Pc, v.PcPrime);

    bool capped = false;
    v.ratio = dilatant_ ? dilatancyRatio(s, capped) : scalar(1);
    v.Pf = v.ratio*v.Pc;
    v.PfPrime = v.ratio*v.PcPrime;
    v.mu = viscosity(s, v.Pf, v.ratio, capped);

    return v;
}


Foam::tmp<Foam::volScalarField>
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
field
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax,
    const quantity q,
    const volScalarField* pfKinPtr,
    const volSymmTensorField* DPtr
) const
{
    checkAlphaLimits(alphaMinFriction.value(), alphaMax.value(), nullptr);

    const fvMesh& mesh = phase.mesh();
    const volScalarField& alpha = phase;

    // Particle properties
    tmp<volScalarField> td(phase.d());
    const volScalarField& d = td();
    const volScalarField& rho = phase.rho();

    if (gMin(d.primitiveField()) <= 0)
    {
        FatalErrorInFunction
            << "Frictional model " << modelName_ << ": particle diameter d"
            << " of phase " << phase.name() << " must be positive, min(d) = "
            << gMin(d.primitiveField()) << " m; check the diameterModel"
            << " entry d of phase " << phase.name()
            << " in constant/phaseProperties" << nl << exit(FatalError);
    }
    if (gMin(rho.primitiveField()) <= 0)
    {
        FatalErrorInFunction
            << "Frictional model " << modelName_ << ": density rho of phase "
            << phase.name() << " must be positive, min(rho) = "
            << gMin(rho.primitiveField()) << nl << exit(FatalError);
    }

    // Granular temperature from the registry
    const word ThetaName(IOobject::groupName("Theta", phase.name()));
    const volScalarField* ThetaPtr =
        mesh.findObject<volScalarField>(ThetaName);

    if (!ThetaPtr && !ThetaWarned_)
    {
        WarningInFunction
            << "Frictional model " << modelName_ << ": field " << ThetaName
            << " not found; using Theta = 0" << endl;
        ThetaWarned_ = true;
    }

    // Strain rate (one cell gradient, shared by the face-averaged form)
    tmp<volTensorField> tgradU;
    if (!DPtr || faceAveragedStrainRate_)
    {
        tgradU = fvc::grad(phase.U());
    }
    tmp<volSymmTensorField> tD;
    if (DPtr)
    {
        tD.cref(*DPtr);
    }
    else
    {
        tD = symm(tgradU());
    }
    if (faceAveragedStrainRate_)
    {
        tD = faceAveragedD(phase.U(), tgradU(), tD());
    }
    const volSymmTensorField& D = tD();

    dimensionSet dims(dimPressure);
    word suffix("Pf");
    switch (q)
    {
        case quantity::Pc: suffix = "Pc"; break;
        case quantity::PfPrime: suffix = "PfPrime"; break;
        case quantity::nu: suffix = "nu"; dims.reset(dimViscosity); break;
        default: break;
    }

    tmp<volScalarField> tresult
    (
        volScalarField::New
        (
            IOobject::groupName(modelName_ + ":" + suffix, phase.name()),
            mesh,
            dimensionedScalar(dims, Zero)
        )
    );
    volScalarField& result = tresult.ref();

    evaluateField
    (
        alpha.primitiveField(),
        D.primitiveField(),
        ThetaPtr ? &ThetaPtr->primitiveField() : nullptr,
        d.primitiveField(),
        rho.primitiveField(),
        pfKinPtr ? &pfKinPtr->primitiveField() : nullptr,
        alphaMinFriction.value(),
        alphaMax.value(),
        q,
        result.primitiveFieldRef()
    );

    volScalarField::Boundary& resultBf = result.boundaryFieldRef();

    forAll(resultBf, patchi)
    {
        if (resultBf[patchi].coupled() || resultBf[patchi].empty())
        {
            continue;
        }

        scalarField values(resultBf[patchi].size(), Zero);

        evaluateField
        (
            alpha.boundaryField()[patchi],
            D.boundaryField()[patchi],
            ThetaPtr ? &ThetaPtr->boundaryField()[patchi] : nullptr,
            d.boundaryField()[patchi],
            rho.boundaryField()[patchi],
            pfKinPtr ? &pfKinPtr->boundaryField()[patchi] : nullptr,
            alphaMinFriction.value(),
            alphaMax.value(),
            q,
            values
        );

        resultBf[patchi] == values;
    }

    result.correctBoundaryConditions();

    return tresult;
}


Foam::tmp<Foam::volScalarField>
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
criticalPressure
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax
) const
{
    return field(phase, alphaMinFriction, alphaMax, quantity::Pc);
}


Foam::tmp<Foam::volScalarField>
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
frictionalPressure
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax
) const
{
    return field(phase, alphaMinFriction, alphaMax, quantity::Pf);
}


Foam::tmp<Foam::volScalarField>
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
frictionalPressurePrime
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax
) const
{
    return field(phase, alphaMinFriction, alphaMax, quantity::PfPrime);
}


Foam::tmp<Foam::volScalarField>
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::nu
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax,
    const volScalarField& pf,
    const volSymmTensorField& D
) const
{
    return field(phase, alphaMinFriction, alphaMax, quantity::nu, &pf, &D);
}


bool
Foam::kineticTheoryModels::frictionalStressModels::vibroBedFrictionalStress::
read()
{
    coeffDict_ <<= dict_.optionalSubDict(modelName_ + "Coeffs");
    readCommon();
    checkDictAlphaLimits();
    return true;
}
