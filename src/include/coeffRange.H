/*---------------------------------------------------------------------------*\
    vibroBed: admissible range of a model coefficient and the readers that
              check it (shared by the vibroBed libraries, header only)
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::coeffRange

Description
    The interval a scalar or label coefficient must lie in, each end open,
    closed or absent, and the functions every vibroBed library reads its
    coefficients with:

        readCheckedCoeff<T>(dict, key, range)          required entry
        readCheckedCoeff<T>(dict, key, range, deflt)   optional entry
        checkCoeff(dict, key, value, range)            a value read otherwise

    A value outside the interval (or not a number) stops the run with a
    FatalIOError naming the dictionary, the entry, its value and the
    interval, e.g.

        Entry 'frequency' = 0 in dictionary
        ".../constant/frameMotionProperties.sinusoidalCoeffs" is out of
        range: it must satisfy 0 < frequency

    The folder src/include has no library: the frictional-stress,
    frame-motion and CFD-DEM libraries include it without linking each other.

Usage
    Make/options: EXE_INC = ... -I$(VIBROBED_SRC)/include
    \verbatim
    #include "coeffRange.H"

    const scalar f =
        readCheckedCoeff<scalar>(coeffs, "frequency", coeffRange::above(0));
    const label n = readCheckedCoeff<label>
    (
        coeffs, "smoothingPasses", coeffRange::atLeast(0), 0
    );
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_coeffRange_H
#define vibroBed_coeffRange_H

#include "dictionary.H"
#include "error.H"

namespace Foam
{

class coeffRange
{
public:

    //- Kind of one end of the interval
    enum class end { none, open, closed };


private:

    scalar lower_;
    end lowerEnd_;
    scalar upper_;
    end upperEnd_;


public:

    // Constructors

        coeffRange
        (
            const scalar lower,
            const end lowerEnd,
            const scalar upper,
            const end upperEnd
        )
        :
            lower_(lower),
            lowerEnd_(lowerEnd),
            upper_(upper),
            upperEnd_(upperEnd)
        {}

        //- lower < x
        static coeffRange above(const scalar lower)
        {
            return coeffRange(lower, end::open, 0, end::none);
        }

        //- lower <= x
        static coeffRange atLeast(const scalar lower)
        {
            return coeffRange(lower, end::closed, 0, end::none);
        }

        //- lower < x < upper
        static coeffRange between(const scalar lower, const scalar upper)
        {
            return coeffRange(lower, end::open, upper, end::open);
        }

        //- lower < x <= upper
        static coeffRange aboveAtMost(const scalar lower, const scalar upper)
        {
            return coeffRange(lower, end::open, upper, end::closed);
        }

        //- lower <= x < upper
        static coeffRange atLeastBelow(const scalar lower, const scalar upper)
        {
            return coeffRange(lower, end::closed, upper, end::open);
        }


    // Member Functions

        //- Does x lie in the interval? (never for NaN)
        bool contains(const scalar x) const
        {
            if (x != x)
            {
                return false;
            }
            if (lowerEnd_ == end::open && !(x > lower_)) return false;
            if (lowerEnd_ == end::closed && !(x >= lower_)) return false;
            if (upperEnd_ == end::open && !(x < upper_)) return false;
            if (upperEnd_ == end::closed && !(x <= upper_)) return false;
            return true;
        }

        //- Write the condition on key, e.g. "0 < key <= 1"
        void writeCondition(Ostream& os, const word& key) const
        {
            if (lowerEnd_ != end::none)
            {
                os  << lower_ << (lowerEnd_ == end::open ? " < " : " <= ");
            }
            os  << key;
            if (upperEnd_ != end::none)
            {
                os  << (upperEnd_ == end::open ? " < " : " <= ") << upper_;
            }
        }
};


//- Stop with a FatalIOError of dict unless range contains value
template<class Type>
inline void checkCoeff
(
    const dictionary& dict,
    const word& key,
    const Type& value,
    const coeffRange& range
)
{
    if (!range.contains(scalar(value)))
    {
        OSstream& os = FatalIOErrorInFunction(dict);
        os  << "Entry '" << key << "' = " << value << " in dictionary "
            << dict.name() << " is out of range: it must satisfy ";
        range.writeCondition(os, key);
        os  << nl << exit(FatalIOError);
    }
}


//- Read the required entry key of dict and check it
template<class Type>
inline Type readCheckedCoeff
(
    const dictionary& dict,
    const word& key,
    const coeffRange& range
)
{
    const Type value(dict.get<Type>(key));
    checkCoeff(dict, key, value, range);
    return value;
}


//- Read the optional entry key of dict (default deflt) and check it
template<class Type>
inline Type readCheckedCoeff
(
    const dictionary& dict,
    const word& key,
    const coeffRange& range,
    const Type& deflt
)
{
    const Type value(dict.getOrDefault<Type>(key, deflt));
    checkCoeff(dict, key, value, range);
    return value;
}

} // End namespace Foam

#endif

// ************************************************************************* //
