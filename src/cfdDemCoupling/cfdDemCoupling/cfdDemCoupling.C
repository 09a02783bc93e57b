/*---------------------------------------------------------------------------*\
    vibroBed: gas side of the CFD-DEM coupling
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "cfdDemCoupling.H"
#include "fvc.H"
#include "OSspecific.H"
#include "mathematicalConstants.H"
#include "zeroGradientFvPatchFields.H"
#include "wallFvPatch.H"
#include "Switch.H"
#include "coeffRange.H"

// * * * * * * * * * * * * * * * Private Functions * * * * * * * * * * * * //

Foam::fileName Foam::cfdDemCoupling::caseDir() const
{
    return mesh_.time().rootPath()/mesh_.time().globalCaseName();
}


Foam::fileName Foam::cfdDemCoupling::restartFile(const word& timeName) const
{
    return caseDir()/"restart"/("liggghts_" + timeName + ".restart");
}


void Foam::cfdDemCoupling::checkTimeStep() const
{
    // Rayleigh time of the smallest parcel (Li et al. 2005 form)
    const scalar Y =
        dict_.found("youngsModulus")
      ? readCheckedCoeff<scalar>
        (
            dict_, "youngsModulus", coeffRange::above(0)
        )
      : dem_->youngsModulus();
    const scalar nu =
        dict_.found("poissonsRatio")
      ? readCheckedCoeff<scalar>
        (
            dict_, "poissonsRatio", coeffRange::atLeastBelow(0, 0.5)
        )
      : dem_->poissonsRatio();
    if (Y <= 0 || nu < 0 || nu >= 0.5)
    {
        FatalIOErrorInFunction(dict_)
            << "Cannot check the DEM time step: Young's modulus " << Y
            << " and Poisson ratio " << nu << " are not given in "
            << "couplingProperties (youngsModulus, poissonsRatio) nor as "
            << "fix property/global in the LIGGGHTS script"
            << exit(FatalIOError);
    }
    if (parts_.size() == 0) return;

    scalar rMin = GREAT, rhoMin = GREAT;
    forAll(parts_.d, i)
    {
        rMin = min(rMin, 0.5*parts_.d[i]);
        rhoMin = min(rhoMin, parts_.rho[i]);
    }
    const scalar G = Y/(2*(1 + nu));
    const scalar tR =
        constant::mathematical::pi*rMin*Foam::sqrt(rhoMin/G)
       /(0.1631*nu + 0.8766);
    const scalar dt = dem_->timeStep();
    Info<< "CFD-DEM: DEM time step " << dt << " s = " << dt/tR
        << " Rayleigh times (t_R = " << tR << " s for r = " << rMin
        << " m, rho = " << rhoMin << ", Y = " << Y << ", nu = " << nu
        << "); limit " << rayleighFraction_ << endl;
    if (dt > rayleighFraction_*tR)
    {
        FatalErrorInFunction
            << "DEM time step " << dt << " s exceeds rayleighFraction "
            << rayleighFraction_ << " x Rayleigh time " << tR << " s = "
            << rayleighFraction_*tR << " s (r = " << rMin << " m, rho = "
            << rhoMin << " kg/m3, Y = " << Y << " Pa, nu = " << nu << ")."
            << nl << "Reduce 'timestep' in the LIGGGHTS script or soften Y."
            << exit(FatalError);
    }
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * //

Foam::cfdDemCoupling::cfdDemCoupling
(
    const fvMesh& mesh,
    const scalar rhoGas,
    const scalar muGas
)
:
    mesh_(mesh),
    dict_
    (
        IOobject
        (
            "couplingProperties",
            mesh.time().constant(),
            mesh,
            IOobject::MUST_READ_IF_MODIFIED,
            IOobject::NO_WRITE
        )
    ),
    rhoG_(rhoGas),
    muG_(muGas),
    couplingInterval_
    (
        readCheckedCoeff<label>
        (
            dict_, "couplingInterval", coeffRange::atLeast(1)
        )
    ),
    cg_
    (
        readCheckedCoeff<scalar>
        (
            dict_, "coarseGrainingFactor", coeffRange::atLeast(1), 1
        )
    ),
    minVoidFraction_
    (
        readCheckedCoeff<scalar>
        (
            dict_, "minVoidFraction", coeffRange::between(0, 1), 0.2
        )
    ),
    rayleighFraction_
    (
        readCheckedCoeff<scalar>
        (
            dict_, "rayleighFraction", coeffRange::aboveAtMost(0, 1), 0.2
        )
    ),
    dumpInterval_
    (
        readCheckedCoeff<scalar>
        (
            dict_, "particleDumpInterval", coeffRange::atLeast(0), 0
        )
    ),
    dem_(),
    voidFraction_(cfdDem::voidFractionModel::New(dict_, mesh)),
    drag_(cfdDem::dragModel::New(dict_)),
    pressureGradient_(dict_),
    nLostTotal_(0),
    mappedVolume_(0),
    voidfraction_
    (
        IOobject
        (
            "voidfraction",
            mesh.time().timeName(),
            mesh,
            IOobject::MUST_READ,
            IOobject::AUTO_WRITE
        ),
        mesh
    ),
    Ksl_
    (
        IOobject
        (
            "Ksl",
            mesh.time().timeName(),
            mesh,
            IOobject::NO_READ,
            IOobject::AUTO_WRITE
        ),
        mesh,
        dimensionedScalar(dimless/dimTime, Zero),
        zeroGradientFvPatchScalarField::typeName
    ),
    Us_
    (
        IOobject
        (
            "Us",
            mesh.time().timeName(),
            mesh,
            IOobject::NO_READ,
            IOobject::AUTO_WRITE
        ),
        mesh,
        dimensionedVector(dimVelocity, Zero),
        zeroGradientFvPatchVectorField::typeName
    )
{
    const Time& runTime = mesh.time();
    const fileName dir = caseDir();
    fileName script = dir/dict_.get<fileName>("liggghtsInput");
    fileName restart;
    if (runTime.value() > 0)
    {
        restart = restartFile(runTime.timeName());
        if (!isFile(restart))
        {
            FatalErrorInFunction
                << "Start time " << runTime.timeName() << " > 0 but the "
                << "LIGGGHTS restart file " << restart << " does not exist"
                << exit(FatalError);
        }
        script = dir/dict_.get<fileName>("liggghtsRestartInput");
        Info<< "CFD-DEM: restarting LIGGGHTS from " << restart << endl;
    }
    if (!isFile(script))
    {
        FatalIOErrorInFunction(dict_)
            << "LIGGGHTS input " << script << " not found"
            << exit(FatalIOError);
    }

    Info<< "CFD-DEM: starting LIGGGHTS with " << script << endl;
    dem_.reset(new cfdDem::liggghtsBridge(dir, script, restart));

    if (dumpInterval_ > 0)
    {
        const label n =
            max(label(1), label(std::round(dumpInterval_/dem_->timeStep())));
        if (Pstream::master()) mkDir(dir/"post");
        dem_->command
        (
            "dump vibroBedDump all custom/vtk " + std::to_string(n) + " "
          + std::string(dir/"post") + "/particles_*.vtk "
            "id type x y z vx vy vz fx fy fz radius"
        );
        Info<< "CFD-DEM: particle dumps every " << n << " DEM steps to "
            << dir/"post" << endl;
    }

    if (dict_.getOrDefault<Switch>("recordForces", false))
    {
        record_.reset
        (
            new cfdDem::forceRecord
            (
                dir/"forceRecord", couplingInterval_, dem_->timeStep()
            )
        );
        Info<< "CFD-DEM: recording forces and gravity per coupling interval"
            << " to " << dir/"forceRecord" << endl;
    }

    // keep the old-time void fraction for ddt(voidfraction)
    voidfraction_.oldTime();

    dem_->gather(parts_);
    Info<< "CFD-DEM: " << parts_.size() << " particles, total volume "
        << particleVolume() << " m3" << endl;
    checkTimeStep();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * //

Foam::scalar Foam::cfdDemCoupling::deltaT() const
{
    return couplingInterval_*dem_->timeStep();
}


Foam::scalar Foam::cfdDemCoupling::particleVolume() const
{
    scalar V = 0;
    forAll(parts_.d, i) V += parts_.volume(i);
    return V;
}


void Foam::cfdDemCoupling::writeGravity(const vector& gEff)
{
    timers_.start("setGravity");
    dem_->setGravity(gEff);
    if (record_.valid()) record_->write(gEff);
    timers_.stop("setGravity");
}


void Foam::cfdDemCoupling::advanceDem()
{
    timers_.start("DEM");
    dem_->run(couplingInterval_);
    timers_.stop("DEM");
}


void Foam::cfdDemCoupling::readParticles()
{
    timers_.start("gather");
    const label nLost = dem_->gather(parts_);
    timers_.stop("gather");
    if (nLost > 0)
    {
        nLostTotal_ += nLost;
        WarningInFunction
            << nLost << " particles left the DEM domain in this step ("
            << nLostTotal_ << " in total, " << parts_.size()
            << " remain) at t = " << mesh_.time().timeName() << endl;
    }
}


void Foam::cfdDemCoupling::locateParticles()
{
    timers_.start("locate");
    voidFraction_->locateCentres(parts_, centreCell_);

    // particles whose centre no rank holds
    labelList held(parts_.size(), 0);
    forAll(centreCell_, i)
    {
        held[i] = (centreCell_[i] >= 0);
    }
    Pstream::listCombineGather(held, plusEqOp<label>());
    Pstream::listCombineScatter(held);
    label nOutside = 0;
    forAll(held, i)
    {
        if (held[i] == 0) ++nOutside;
    }
    if (nOutside > 0)
    {
        WarningInFunction
            << nOutside << " of " << parts_.size() << " particles lie "
            << "outside the gas mesh at t = " << mesh_.time().timeName()
            << "; they feel no gas force" << endl;
    }
    timers_.stop("locate");
}


void Foam::cfdDemCoupling::updateVoidFraction()
{
    timers_.start("voidFraction");
    const scalarField& V = mesh_.V();
    scalarField solidVolume(mesh_.nCells(), Zero);
    scalar mapped =
        voidFraction_->addSolidVolume(parts_, centreCell_, solidVolume);
    reduce(mapped, sumOp<scalar>());
    mappedVolume_ = mapped;

    scalarField& eps = voidfraction_.primitiveFieldRef();
    eps = 1 - solidVolume/V;

    // guards
    label nLow = 0, worst = -1;
    scalar epsMin = GREAT;
    forAll(eps, celli)
    {
        if (eps[celli] < epsMin) { epsMin = eps[celli]; worst = celli; }
        if (eps[celli] < minVoidFraction_) ++nLow;
    }
    scalar epsMinAll = epsMin;
    reduce(epsMinAll, minOp<scalar>());
    reduce(nLow, sumOp<label>());
    if (epsMinAll <= 0)
    {
        if (epsMin <= 0)
        {
            FatalErrorInFunction
                << "Void fraction " << epsMin << " <= 0 in cell " << worst
                << " at " << mesh_.C()[worst] << " (solid volume "
                << solidVolume[worst] << " m3 in a cell of " << V[worst]
                << " m3) at t = " << mesh_.time().timeName() << nl
                << "Cells are too small for the parcels: use the divided "
                << "void-fraction model, larger cells or smaller parcels."
                << exit(FatalError);
        }
        FatalErrorInFunction << "Void fraction <= 0 on another rank"
            << exit(FatalError);
    }
    if (nLow > 0)
    {
        WarningInFunction
            << nLow << " cells have a void fraction below minVoidFraction "
            << minVoidFraction_ << " (minimum " << epsMinAll << ") at t = "
            << mesh_.time().timeName() << endl;
    }
    voidfraction_.correctBoundaryConditions();
    timers_.stop("voidFraction");
}


void Foam::cfdDemCoupling::updateExchange(const volVectorField& U)
{
    timers_.start("drag");
    const scalarField& V = mesh_.V();
    const scalarField& eps = voidfraction_.primitiveField();
    const scalar cg3 = cg_*cg_*cg_;
    C_.setSize(parts_.size());
    C_ = 0;
    scalarField CSum(mesh_.nCells(), Zero);
    vectorField CuSum(mesh_.nCells(), Zero);
    forAll(centreCell_, i)
    {
        const label c = centreCell_[i];
        if (c < 0) continue;
        const scalar magUr = mag(U[c] - parts_.v[i]);
        C_[i] =
            cg3*drag_->coeff(eps[c], parts_.d[i]/cg_, magUr, rhoG_, muG_);
        CSum[c] += C_[i];
        CuSum[c] += C_[i]*parts_.v[i];
    }
    Ksl_.primitiveFieldRef() = CSum/(rhoG_*V);
    Ksl_.correctBoundaryConditions();
    vectorField& Us = Us_.primitiveFieldRef();
    forAll(Us, c)
    {
        Us[c] = CSum[c] > 0 ? vector(CuSum[c]/CSum[c]) : vector(Zero);
    }
    Us_.correctBoundaryConditions();
    timers_.stop("drag");
}


void Foam::cfdDemCoupling::computeForces
(
    const volVectorField& U,
    const volScalarField& p
)
{
    timers_.start("forces");
    // p is kinematic (p/rho_g)
    volVectorField gradp(rhoG_*fvc::grad(p));

    // The cells on the distributor (a zeroGradient pressure patch the gas enters
    // through a fixed velocity; not a wall): Gauss takes the patch value equal to
    // the cell value there, which halves the gradient normal to the patch.  The
    // one-sided difference to the next cell is twice that component; without it
    // the particles lying on the distributor lose half their pressure-gradient
    // force and rest on the floor.
    forAll(p.boundaryField(), patchi)
    {
        const fvPatchScalarField& pp = p.boundaryField()[patchi];
        if
        (
            isA<zeroGradientFvPatchScalarField>(pp)
         && U.boundaryField()[patchi].fixesValue()
         && !isA<wallFvPatch>(pp.patch())
        )
        {
            const labelUList& cells = pp.patch().faceCells();
            const vectorField nf(pp.patch().nf());
            forAll(cells, facei)
            {
                vector& g = gradp[cells[facei]];
                g += nf[facei]*(nf[facei] & g);
            }
        }
    }

    F_.setSize(parts_.size());
    F_ = Zero;
    forAll(centreCell_, i)
    {
        const label c = centreCell_[i];
        if (c < 0) continue;
        F_[i] =
            C_[i]*(U[c] - parts_.v[i])
          + pressureGradient_.force(parts_.volume(i), gradp[c]);
    }
    timers_.stop("forces");
}


void Foam::cfdDemCoupling::writeForces()
{
    timers_.start("setForces");
    Pstream::listCombineGather(F_, plusEqOp<vector>());
    Pstream::listCombineScatter(F_);
    dem_->setForces(parts_, F_);
    if (record_.valid()) record_->setForces(parts_.tag, F_);
    timers_.stop("setForces");
}


void Foam::cfdDemCoupling::evolve(const vector& gEff)
{
    writeGravity(gEff);
    advanceDem();
}


void Foam::cfdDemCoupling::update(const volVectorField& U)
{
    readParticles();
    locateParticles();
    updateVoidFraction();
    updateExchange(U);
}


void Foam::cfdDemCoupling::sendForces
(
    const volVectorField& U,
    const volScalarField& p
)
{
    computeForces(U, p);
    writeForces();
}


void Foam::cfdDemCoupling::write()
{
    if (mesh_.time().writeTime())
    {
        // LIGGGHTS 3.8 aborts write_restart of a domain without atoms with
        // an unrelated message ("Atom types must start from 1"); once every
        // particle has left, say so and write the gas only
        if (parts_.size() == 0 && nLostTotal_ > 0)
        {
            WarningInFunction
                << "No particles remain (all " << nLostTotal_ << " left the DEM"
                << " domain): the LIGGGHTS restart file of t = "
                << mesh_.time().timeName() << " is not written, so the run"
                << " cannot be restarted from this time" << endl;
            return;
        }
        if (Pstream::master()) mkDir(caseDir()/"restart");
        dem_->writeRestart(restartFile(mesh_.time().timeName()));
    }
}


void Foam::cfdDemCoupling::printTimings() const
{
    const cfdDem::couplingTimers& t = timers_;
    Info<< "CFD-DEM timings [s]: DEM " << t.wall("setGravity") + t.wall("DEM")
        << ", exchange " << t.wall("gather") + t.wall("setForces")
        << ", mapping/forces "
        << t.wall("locate") + t.wall("voidFraction") + t.wall("drag")
         + t.wall("forces")
        << endl;
    timers_.print(Info, "CFD-DEM timer");
    label nTree = voidFraction_->nTreeSearches();
    reduce(nTree, sumOp<label>());
    Info<< "CFD-DEM particle search: " << nTree << " points needed the "
        << "octree (the face-plane test could not decide)" << endl;
    const cfdDem::liggghtsBridge& d = dem_();
    const double other =
        d.loopTime(0) - d.loopTime(1) - d.loopTime(2) - d.loopTime(3)
      - d.loopTime(4);
    Info<< "CFD-DEM LIGGGHTS loop [s]: total " << d.loopTime(0)
        << ", Pair " << d.loopTime(1) << ", Neigh " << d.loopTime(2)
        << ", Comm " << d.loopTime(3) << ", Outpt " << d.loopTime(4)
        << ", Modify " << d.loopTime(5) << ", Other (incl. Modify) "
        << other << "; neighbour-list builds " << d.neighbourBuilds()
        << ", neighbour pairs now " << d.neighbourPairs() << endl;
}


// ************************************************************************* //
