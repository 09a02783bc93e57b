/*---------------------------------------------------------------------------*\
    vibroBed: in-process LIGGGHTS bridge of the CFD-DEM coupling
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include <mpi.h>

#include "liggghtsBridge.H"
#include "error.H"
#include "IOstreams.H"
#include "mathematicalConstants.H"

// LIGGGHTS (Debian libliggghts-dev, /usr/include/liggghts)
#include "lammps.h"
#include "input.h"
#include "atom.h"
#include "update.h"
#include "modify.h"
#include "fix.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "timer.h"
#include "neighbor.h"
#include "neigh_list.h"

#include <vector>
#include <sstream>
#include <iomanip>

// * * * * * * * * * * * * * * * Private Functions * * * * * * * * * * * * //

void Foam::cfdDem::liggghtsBridge::findDragFix()
{
    LAMMPS_NS::Fix* f = lmp_->modify->find_fix_property
    (
        "dragforce", "property/atom", "vector", 0, 0, "vibroBed", false
    );
    if (!f)
    {
        FatalErrorInFunction
            << "The LIGGGHTS script declares no per-atom property"
            << " 'dragforce'."
            << nl << "Add to it:" << nl
            << "    fix cfd  all couple/cfd couple_every 1 mpi" << nl
            << "    fix cfd2 all couple/cfd/force" << nl
            << exit(FatalError);
    }
    dragFix_ = static_cast<void*>(f);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * //

Foam::cfdDem::liggghtsBridge::liggghtsBridge
(
    const fileName& caseDir,
    const fileName& script,
    const fileName& restartFile
)
:
    lmp_(nullptr),
    ownsMPI_(false),
    nPrevious_(-1),
    dragFix_(nullptr),
    loopTimes_{0, 0, 0, 0, 0, 0},
    nBuilds_(0),
    firstRun_(true)
{
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised)
    {
        MPI_Init(nullptr, nullptr);
        ownsMPI_ = true;
    }

    const std::string screen = caseDir/"log.liggghts.screen";
    const std::string log = caseDir/"log.liggghts";
    // never "-screen none": it crashes the 3.8 library
    std::vector<std::string> args
        {"liggghts", "-screen", screen, "-log", log};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(&a[0]);
    int argc = argv.size();
    char** argvp = argv.data();

    lmp_ = new LAMMPS_NS::LAMMPS(argc, argvp, MPI_COMM_WORLD);

    // scripts refer to files relative to the case
    {
        std::ostringstream os;
        os << "variable vibroBed_case string " << std::string(caseDir);
        command(os.str());
    }
    if (!restartFile.empty())
    {
        std::ostringstream os;
        os << "variable vibroBed_restartFile string "
           << std::string(restartFile);
        command(os.str());
    }

    lmp_->input->file(std::string(script).c_str());

    // container-frame gravity, driven by variables the solver updates
    command("variable vibroBed_gx equal 0");
    command("variable vibroBed_gy equal 0");
    command("variable vibroBed_gz equal -1");
    command("variable vibroBed_gm equal 0");
    command
    (
        "fix vibroBedGravity all gravity v_vibroBed_gm vector "
        "v_vibroBed_gx v_vibroBed_gy v_vibroBed_gz"
    );

    // LIGGGHTS initialises the fixes (and clears "dragforce") in the set-up
    // of its first run: do that now, so the forces the solver sets before
    // the first coupling interval act during it (run() then recomputes the
    // step-0 forces once, with the solver's gravity and forces)
    command("run 0 post no");

    findDragFix();
}


// * * * * * * * * * * * * * * * * Destructor  * * * * * * * * * * * * * * //

Foam::cfdDem::liggghtsBridge::~liggghtsBridge()
{
    delete lmp_;
    if (ownsMPI_)
    {
        int finalised = 0;
        MPI_Finalized(&finalised);
        if (!finalised) MPI_Finalize();
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * //

void Foam::cfdDem::liggghtsBridge::command(const std::string& cmd)
{
    lmp_->input->one(cmd.c_str());
}


void Foam::cfdDem::liggghtsBridge::run(const label nSteps)
{
    // "pre no" keeps the forces of the previous step; the first interval
    // recomputes them, as the step-0 forces of run 0 had no gravity or drag
    std::ostringstream os;
    os << "run " << nSteps << (firstRun_ ? " pre yes" : " pre no")
       << " post no";
    firstRun_ = false;
    const LAMMPS_NS::bigint builds0 = lmp_->neighbor->ncalls;
    command(os.str());
    nBuilds_ += label(lmp_->neighbor->ncalls - builds0);

    // LIGGGHTS resets its timers at every run: keep the sums
    const double* a = lmp_->timer->array;
    loopTimes_[0] += a[TIME_LOOP];
    loopTimes_[1] += a[TIME_PAIR];
    loopTimes_[2] += a[TIME_NEIGHBOR];
    loopTimes_[3] += a[TIME_COMM];
    loopTimes_[4] += a[TIME_OUTPUT];
    loopTimes_[5] += a[TIME_MODIFY];
}


Foam::label Foam::cfdDem::liggghtsBridge::neighbourPairs() const
{
    long n = 0;
    const LAMMPS_NS::Neighbor& nb = *lmp_->neighbor;
    if (nb.nlist > 0 && nb.lists[0] && nb.lists[0]->numneigh)
    {
        const LAMMPS_NS::NeighList& l = *nb.lists[0];
        for (int i = 0; i < l.inum; ++i) n += l.numneigh[i];
    }
    MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    return label(n);
}


Foam::scalar Foam::cfdDem::liggghtsBridge::timeStep() const
{
    return lmp_->update->dt;
}


Foam::label Foam::cfdDem::liggghtsBridge::timeStepIndex() const
{
    return label(lmp_->update->ntimestep);
}


Foam::FixedList<Foam::scalar, 4> Foam::cfdDem::liggghtsBridge::gravityWords
(
    const vector& g
)
{
    const scalar m = mag(g);
    const vector e = (m > VSMALL) ? g/m : vector(0, 0, -1);
    return FixedList<scalar, 4>({e.x(), e.y(), e.z(), m});
}


void Foam::cfdDem::liggghtsBridge::setGravity(const vector& g)
{
    const FixedList<scalar, 4> w = gravityWords(g);
    const char* names[4] =
        {"vibroBed_gx", "vibroBed_gy", "vibroBed_gz", "vibroBed_gm"};
    std::ostringstream os;
    os << std::setprecision(17);
    for (int k = 0; k < 4; ++k)
    {
        os.str("");
        os << "variable " << names[k] << " equal " << w[k];
        command(os.str());
    }
}


Foam::label Foam::cfdDem::liggghtsBridge::gather(particleSet& parts)
{
    LAMMPS_NS::Atom& atom = *lmp_->atom;
    const int nLocal = atom.nlocal;
    const int nVal = 9;

    std::vector<double>& sendBuf = sendBuf_;
    sendBuf.resize(size_t(nLocal)*nVal);
    for (int i = 0; i < nLocal; ++i)
    {
        double* b = &sendBuf[size_t(i)*nVal];
        const double r = atom.radius[i];
        b[0] = atom.x[i][0]; b[1] = atom.x[i][1]; b[2] = atom.x[i][2];
        b[3] = atom.v[i][0]; b[4] = atom.v[i][1]; b[5] = atom.v[i][2];
        b[6] = r;
        b[7] = atom.rmass[i]/(4.0/3.0*constant::mathematical::pi*r*r*r);
        b[8] = atom.tag[i];
    }

    int nProcs = 1, myRank = 0;
    MPI_Comm_size(MPI_COMM_WORLD, &nProcs);
    MPI_Comm_rank(MPI_COMM_WORLD, &myRank);

    std::vector<int> counts(nProcs), displs(nProcs);
    MPI_Allgather
    (
        &nLocal, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD
    );
    int nTotal = 0;
    for (int p = 0; p < nProcs; ++p)
    {
        displs[p] = nTotal;
        nTotal += counts[p];
    }
    parts.localStart = displs[myRank];
    parts.localSize = nLocal;

    std::vector<int> countsV(nProcs), displsV(nProcs);
    for (int p = 0; p < nProcs; ++p)
    {
        countsV[p] = counts[p]*nVal;
        displsV[p] = displs[p]*nVal;
    }
    // one rank: the local buffer is the whole list
    std::vector<double>& recvBuf = (nProcs == 1 ? sendBuf_ : recvBuf_);
    if (nProcs > 1)
    {
        recvBuf.resize(size_t(nTotal)*nVal);
        MPI_Allgatherv
        (
            sendBuf.data(), nLocal*nVal, MPI_DOUBLE,
            recvBuf.data(), countsV.data(), displsV.data(), MPI_DOUBLE,
            MPI_COMM_WORLD
        );
    }

    parts.x.setSize(nTotal);
    parts.v.setSize(nTotal);
    parts.d.setSize(nTotal);
    parts.rho.setSize(nTotal);
    parts.tag.setSize(nTotal);
    for (int i = 0; i < nTotal; ++i)
    {
        const double* b = &recvBuf[size_t(i)*nVal];
        parts.x[i] = point(b[0], b[1], b[2]);
        parts.v[i] = vector(b[3], b[4], b[5]);
        parts.d[i] = 2*b[6];
        parts.rho[i] = b[7];
        parts.tag[i] = label(b[8]);
    }

    label nLost = 0;
    if (nPrevious_ >= 0 && nTotal < nPrevious_)
    {
        nLost = nPrevious_ - nTotal;
    }
    nPrevious_ = nTotal;
    return nLost;
}


void Foam::cfdDem::liggghtsBridge::setForces
(
    const particleSet& parts,
    const vectorField& F
)
{
    LAMMPS_NS::FixPropertyAtom* fix =
        static_cast<LAMMPS_NS::FixPropertyAtom*>(dragFix_);
    double** f = fix->array_atom;
    const int nLocal = lmp_->atom->nlocal;
    if (nLocal != parts.localSize)
    {
        FatalErrorInFunction
            << "LIGGGHTS holds " << nLocal << " local atoms but "
            << parts.localSize << " were gathered" << exit(FatalError);
    }
    for (int i = 0; i < nLocal; ++i)
    {
        const vector& Fi = F[parts.localStart + i];
        f[i][0] = Fi.x(); f[i][1] = Fi.y(); f[i][2] = Fi.z();
    }
}


Foam::scalar Foam::cfdDem::liggghtsBridge::youngsModulus() const
{
    LAMMPS_NS::Fix* f = lmp_->modify->find_fix_property
    (
        "youngsModulus", "property/global", "peratomtype", 0, 0,
        "vibroBed", false
    );
    if (!f) return -1;
    LAMMPS_NS::FixPropertyGlobal* g =
        static_cast<LAMMPS_NS::FixPropertyGlobal*>(f);
    scalar Y = -1;
    for (int i = 0; i < lmp_->atom->ntypes; ++i)
    {
        Y = max(Y, g->compute_vector(i));
    }
    return Y;
}


Foam::scalar Foam::cfdDem::liggghtsBridge::poissonsRatio() const
{
    LAMMPS_NS::Fix* f = lmp_->modify->find_fix_property
    (
        "poissonsRatio", "property/global", "peratomtype", 0, 0,
        "vibroBed", false
    );
    if (!f) return -1;
    LAMMPS_NS::FixPropertyGlobal* g =
        static_cast<LAMMPS_NS::FixPropertyGlobal*>(f);
    scalar nu = -1;
    for (int i = 0; i < lmp_->atom->ntypes; ++i)
    {
        nu = max(nu, g->compute_vector(i));
    }
    return nu;
}


void Foam::cfdDem::liggghtsBridge::writeRestart(const fileName& file)
{
    command("write_restart " + std::string(file));
}


// ************************************************************************* //
