/*---------------------------------------------------------------------------*\
    vibroBed: per-interval record of the gravity and fluid forces the
              CFD-DEM coupling hands to LIGGGHTS, for a LIGGGHTS-only replay
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::forceRecord

Description
    Written by the master rank into <case>/forceRecord/ (truncated when the
    run starts):
        fx.atom fy.atom fz.atom   one set per coupling interval: a line with
                                  the particle count, then "tag value" lines
                                  (LIGGGHTS 'variable name atomfile file')
        gx.txt gy.txt gz.txt gm.txt
                                  one line per interval: the direction and
                                  magnitude of g_eff (LIGGGHTS 'variable name
                                  file file')
        info                      coupling interval and DEM time step
    Values are printed with 17 significant digits, so LIGGGHTS reads back
    the doubles the coupled run set.  Set k holds what acts during the k-th
    'run couplingInterval' of the coupled run.

    Use: the coupling-overhead benchmark (tests/benchmarks) replays a coupled
    run with the same LIGGGHTS script plus 'fix addforce' and 'fix gravity'
    driven by these variables, which gives "LIGGGHTS alone on the same
    particles and DEM steps" doing the same collision work.  The record costs
    about 3 x 25 bytes per particle and interval: off by default.

Usage
    constant/couplingProperties:
    \verbatim
    recordForces    on;     // default off
    \endverbatim

SourceFiles
    forceRecord.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_forceRecord_H
#define vibroBed_cfdDem_forceRecord_H

#include "OFstream.H"
#include "PtrList.H"
#include "vectorField.H"
#include "labelList.H"

namespace Foam
{
namespace cfdDem
{

class forceRecord
{
    // Private data

        //- fx, fy, fz, gx, gy, gz, gm (master only)
        PtrList<OFstream> files_;

        //- Forces and particle tags of the last sendForces (global order)
        vectorField forces_;
        labelList tags_;

public:

    //- Open the files in dir (master rank); the coupling interval and DEM
    //  step go into dir/info
    forceRecord
    (
        const fileName& dir,
        const label couplingInterval,
        const scalar demTimeStep
    );

    forceRecord(const forceRecord&) = delete;
    void operator=(const forceRecord&) = delete;


    // Member Functions

        //- Keep the forces just handed to LIGGGHTS
        void setForces(const labelList& tags, const vectorField& F);

        //- Write the set for the interval about to run under gravity g
        void write(const vector& g);
};

} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //
