/*---------------------------------------------------------------------------*\
    vibroBed: in-process LIGGGHTS 3.8 instance of the CFD-DEM coupling, on
              the same MPI ranks as the gas solver
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::liggghtsBridge

Description
    Runs the user's LIGGGHTS input script, advances the DEM by a number of
    steps, gathers the particle state and hands the fluid forces to the
    per-atom property "dragforce" that LIGGGHTS' fix couple/cfd/force adds
    to the particles.

    The script is a normal LIGGGHTS input (box, materials, walls, insertion,
    integrator) that also declares

        fix cfd  all couple/cfd couple_every <n> mpi
        fix cfd2 all couple/cfd/force

    and contains no 'run'.  The bridge adds the container-frame gravity
    itself (fix vibroBedGravity, driven by equal-style variables updated
    every coupling step), so the script must not declare fix gravity.

    Exchange: each rank's local atoms are gathered to all ranks with one
    MPI_Allgatherv (9 doubles per particle).  This is the only class of the
    coupling that calls MPI directly: LIGGGHTS is given MPI_COMM_WORLD;
    everything else reduces through OpenFOAM's Pstream.  See
    docs/models/cfdDemCoupling.md for the measured cost.

Usage
    constant/couplingProperties (read by cfdDemCoupling):
    \verbatim
    liggghtsInput           "in.liggghts";          // relative to the case
    liggghtsRestartInput    "in.liggghts.restart";  // when startTime > 0
    \endverbatim
    The script may use ${vibroBed_case} (the case folder) and, on restart,
    ${vibroBed_restartFile}.

SourceFiles
    liggghtsBridge.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_liggghtsBridge_H
#define vibroBed_cfdDem_liggghtsBridge_H

#include "particleSet.H"
#include "fileName.H"
#include "vector.H"
#include "FixedList.H"
#include <string>
#include <vector>

namespace LAMMPS_NS { class LAMMPS; }

namespace Foam
{
namespace cfdDem
{

class liggghtsBridge
{
    // Private data

        LAMMPS_NS::LAMMPS* lmp_;

        //- Did we call MPI_Init (serial runs)?
        bool ownsMPI_;

        //- Number of particles at the previous gather
        label nPrevious_;

        //- Cached "dragforce" per-atom property
        void* dragFix_;

        //- LIGGGHTS' loop timers summed over the runs of this bridge:
        //  loop, pair, neighbour, comm, output, modify [s]
        double loopTimes_[6];

        //- Neighbour-list builds during run() (LIGGGHTS resets its own
        //  count at every init, e.g. write_restart)
        label nBuilds_;

        //- No coupling interval has run yet
        bool firstRun_;

        //- Exchange buffers, kept between coupling steps
        std::vector<double> sendBuf_, recvBuf_;


    // Private Member Functions

        void findDragFix();


public:

    // Constructors

        //- Start LIGGGHTS and run a script. When restartFile is not empty
        //  the variable vibroBed_restartFile is defined before the script.
        liggghtsBridge
        (
            const fileName& caseDir,
            const fileName& script,
            const fileName& restartFile
        );

        liggghtsBridge(const liggghtsBridge&) = delete;
        void operator=(const liggghtsBridge&) = delete;


    //- Destructor
    ~liggghtsBridge();


    // Member Functions

        //- Execute one LIGGGHTS command
        void command(const std::string& cmd);

        //- Advance nSteps DEM steps
        void run(const label nSteps);

        //- DEM time step [s]
        scalar timeStep() const;

        //- Current DEM step counter
        label timeStepIndex() const;

        //- Set the gravity vector (fix vibroBedGravity)
        void setGravity(const vector& g);

        //- The values setGravity hands to LIGGGHTS (printed with 17
        //  digits): direction x, y, z and magnitude
        static FixedList<scalar, 4> gravityWords(const vector& g);

        //- Gather every particle to every rank; returns the number lost
        //  since the previous gather (>= 0)
        label gather(particleSet& parts);

        //- Set the per-atom "dragforce" of this rank's atoms from the global
        //  force list (same order as the last gather)
        void setForces(const particleSet& parts, const vectorField& F);

        //- Largest Young's modulus and Poisson ratio declared in the script
        //  (fix property/global youngsModulus/poissonsRatio); -1 if absent
        scalar youngsModulus() const;
        scalar poissonsRatio() const;

        //- LIGGGHTS' own loop breakdown summed over all runs [s]:
        //  0 loop, 1 pair, 2 neigh, 3 comm, 4 output, 5 modify
        double loopTime(const int i) const { return loopTimes_[i]; }

        //- Number of neighbour-list builds during the runs so far
        label neighbourBuilds() const { return nBuilds_; }

        //- Pairs in the current (first) neighbour list, all ranks
        //  (collective); LIGGGHTS' "Neighs" figure
        label neighbourPairs() const;

        //- Write a LIGGGHTS restart file (collective)
        void writeRestart(const fileName& file);
};

} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //
