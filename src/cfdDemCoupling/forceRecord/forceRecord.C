/*---------------------------------------------------------------------------*\
    vibroBed: per-interval force record of the CFD-DEM coupling
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "forceRecord.H"
#include "liggghtsBridge.H"
#include "OSspecific.H"
#include "Pstream.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * //

Foam::cfdDem::forceRecord::forceRecord
(
    const fileName& dir,
    const label couplingInterval,
    const scalar demTimeStep
)
:
    files_(),
    forces_(),
    tags_()
{
    if (!Pstream::master()) return;

    mkDir(dir);
    const char* names[7] =
        {"fx.atom", "fy.atom", "fz.atom", "gx.txt", "gy.txt", "gz.txt",
         "gm.txt"};
    files_.setSize(7);
    for (label k = 0; k < 7; ++k)
    {
        files_.set(k, new OFstream(dir/names[k]));
        files_[k].precision(17);
    }
    OFstream info(dir/"info");
    info.precision(17);
    info<< "couplingInterval " << couplingInterval << nl
        << "demTimeStep " << demTimeStep << nl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * //

void Foam::cfdDem::forceRecord::setForces
(
    const labelList& tags,
    const vectorField& F
)
{
    // only the master writes; every rank holds the full list after the
    // force reduction
    if (!Pstream::master()) return;
    tags_ = tags;
    forces_ = F;
}


void Foam::cfdDem::forceRecord::write(const vector& g)
{
    if (!Pstream::master()) return;

    for (direction d = 0; d < 3; ++d)
    {
        OFstream& os = files_[d];
        os  << forces_.size() << nl;
        forAll(forces_, i)
        {
            os  << tags_[i] << ' ' << forces_[i][d] << nl;
        }
    }
    const FixedList<scalar, 4> w = liggghtsBridge::gravityWords(g);
    for (label k = 0; k < 4; ++k)
    {
        files_[3 + k] << w[k] << nl;
    }
}


// ************************************************************************* //
