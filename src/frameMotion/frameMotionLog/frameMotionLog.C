/*---------------------------------------------------------------------------*\
    vibroBed: time series of the container-frame motion
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "frameMotionLog.H"
#include "frameMotionModel.H"
#include "OSspecific.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * //

Foam::frameMotionLog::frameMotionLog
(
    const Time& runTime,
    const frameMotionModel& frame
)
:
    frame_(frame),
    osPtr_()
{
    if (!Pstream::master())
    {
        return;
    }

    const fileName dir
    (
        runTime.globalPath()/"postProcessing"/"frameMotion"
       /runTime.timeName()
    );
    mkDir(dir);
    osPtr_.reset(new OFstream(dir/"frameMotion.dat"));
    OFstream& os = osPtr_();
    os.precision(10);
    os  << "# frame motion model: " << frame_.type() << nl
        << "# direction: " << frame_.direction() << nl
        << "# period [s]: " << frame_.period() << nl
        << "# t  x_x x_y x_z  v_x v_y v_z  a_x a_y a_z  gEff_x gEff_y gEff_z"
        << "  (SI)" << endl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * //

void Foam::frameMotionLog::write(const scalar t, const vector& g)
{
    if (!osPtr_.valid())
    {
        return;
    }

    const vector x(frame_.displacement(t));
    const vector v(frame_.velocity(t));
    const vector a(frame_.acceleration(t));
    const vector gEff(frame_.gEffective(g, t));

    OFstream& os = osPtr_();
    os  << t << tab
        << x.x() << ' ' << x.y() << ' ' << x.z() << tab
        << v.x() << ' ' << v.y() << ' ' << v.z() << tab
        << a.x() << ' ' << a.y() << ' ' << a.z() << tab
        << gEff.x() << ' ' << gEff.y() << ' ' << gEff.z()
        << endl;
}


// ************************************************************************* //
