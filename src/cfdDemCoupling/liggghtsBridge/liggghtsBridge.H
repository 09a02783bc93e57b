/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     liggghtsBridge.H
    Purpose:  In-process LIGGGHTS 3.8 instance on the same MPI ranks as the
              gas solver: runs the user's input script, advances the DEM by a
              number of steps, gathers particle state and hands fluid forces
              to the per-atom property "dragforce" that LIGGGHTS'
              fix couple/cfd/force adds to the particles.
    License:  GPL-3.0-or-later

Description
    The user's script is a normal LIGGGHTS input (box, materials, walls,
    insertion, integrator) that also declares

        fix cfd  all couple/cfd couple_every <n> mpi
        fix cfd2 all couple/cfd/force

    and contains no 'run'.  The bridge adds the container-frame gravity itself
    (fix vibroBedGravity, driven by equal-style variables updated every
    coupling step), so the script must not declare fix gravity.

    Exchange: each rank's local atoms are gathered to all ranks with one
    MPI_Allgatherv (9 doubles per particle); forces come back with one
    MPI_Allreduce of 3 doubles per particle.  See docs/models/cfdDemCoupling.md
    for the measured cost.
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_liggghtsBridge_H
#define vibroBed_liggghtsBridge_H

#include "particleSet.H"
#include "fileName.H"
#include "vector.H"
#include <string>

namespace LAMMPS_NS { class LAMMPS; }

namespace Foam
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

        //- Write a LIGGGHTS restart file (collective)
        void writeRestart(const fileName& file);
};

} // End namespace Foam

#endif
