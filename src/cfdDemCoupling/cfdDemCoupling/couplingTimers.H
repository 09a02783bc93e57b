/*---------------------------------------------------------------------------*\
    vibroBed -- CFD-DEM coupling
    File:     couplingTimers.H
    Purpose:  Named wall-clock and process-CPU accumulators for the parts of
              a CFD-DEM step (DEM, exchange, mapping, gas solve, output), so
              the coupling overhead can be split on a shared machine where
              wall-clock figures alone are noisy.
    License:  GPL-3.0-or-later

Description
    Usage (in the solver or the coupling):
    \verbatim
        timers.start("pEqn");
        ...
        timers.stop("pEqn");
        timers.print(Info);   // one line per section: wall, CPU, calls
    \endverbatim
    Sections print in the order they were first started.
\*---------------------------------------------------------------------------*/

#ifndef vibroBed_couplingTimers_H
#define vibroBed_couplingTimers_H

#include "word.H"
#include "DynamicList.H"
#include "Ostream.H"
#include <ctime>

namespace Foam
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

} // End namespace Foam

#endif
