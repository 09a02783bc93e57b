/*---------------------------------------------------------------------------*\
    vibroBed: named wall-clock and process-CPU timers of the CFD-DEM
              coupling and its solver (header only)
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::cfdDem::couplingTimers

Description
    Accumulators for the parts of a CFD-DEM step (DEM, each exchanged
    quantity, gas solve, output), so the coupling overhead can be split on a
    shared machine where wall-clock figures alone are noisy.  The one timer
    system of the coupling: cfdDemCoupling times its pieces with it and the
    solver adds its own sections.  Wall time is CLOCK_MONOTONIC (usable
    before MPI is initialised), CPU time CLOCK_PROCESS_CPUTIME_ID.

Usage
    \verbatim
        timers.start("pEqn");
        ...
        timers.stop("pEqn");
        timers.print(Info, "CFD-DEM timer");  // per section: wall, CPU, calls
    \endverbatim
    Sections print in the order they were first started.

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_cfdDem_couplingTimers_H
#define vibroBed_cfdDem_couplingTimers_H

#include "word.H"
#include "DynamicList.H"
#include "Ostream.H"
#include <ctime>

namespace Foam
{
namespace cfdDem
{

class couplingTimers
{
    struct section
    {
        word name;
        double wall = 0, cpu = 0;
        double wall0 = 0, cpu0 = 0;
        label calls = 0;
    };

    DynamicList<section> sections_;

    section& find(const word& name)
    {
        for (section& s : sections_)
        {
            if (s.name == name) return s;
        }
        sections_.append(section());
        sections_.last().name = name;
        return sections_.last();
    }

public:

    //- Process CPU time (user + system) since the process started [s]
    static double cpuNow()
    {
        timespec ts;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        return double(ts.tv_sec) + 1e-9*double(ts.tv_nsec);
    }

    //- Monotonic wall clock [s] (usable before MPI_Init)
    static double wallNow()
    {
        timespec ts;
        clock_gettime(CLOCK_MONOTONIC, &ts);
        return double(ts.tv_sec) + 1e-9*double(ts.tv_nsec);
    }

    void start(const word& name)
    {
        section& s = find(name);
        s.wall0 = wallNow();
        s.cpu0 = cpuNow();
    }

    void stop(const word& name)
    {
        section& s = find(name);
        s.wall += wallNow() - s.wall0;
        s.cpu += cpuNow() - s.cpu0;
        ++s.calls;
    }

    //- Add time measured elsewhere (e.g. LIGGGHTS' own timers)
    void add(const word& name, const double wall, const double cpu = 0)
    {
        section& s = find(name);
        s.wall += wall;
        s.cpu += cpu;
        ++s.calls;
    }

    double wall(const word& name) const
    {
        for (const section& s : sections_)
        {
            if (s.name == name) return s.wall;
        }
        return 0;
    }

    double cpu(const word& name) const
    {
        for (const section& s : sections_)
        {
            if (s.name == name) return s.cpu;
        }
        return 0;
    }

    void print(Ostream& os, const word& title) const
    {
        for (const section& s : sections_)
        {
            os  << title << ' ' << s.name << ": wall " << s.wall
                << " s, CPU " << s.cpu << " s, calls " << s.calls << nl;
        }
        os.flush();
    }
};

} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //
