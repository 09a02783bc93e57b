/*---------------------------------------------------------------------------*\
    vibroBed: base class of the CFD-DEM drag laws
    License: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "dragModel.H"
#include "error.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(dragModel, 0);
    defineRunTimeSelectionTable(dragModel, dictionary);
}
}


Foam::autoPtr<Foam::cfdDem::dragModel> Foam::cfdDem::dragModel::New
(
    const dictionary& dict
)
{
    const word modelType(dict.get<word>("dragModel"));

    Info<< "Selecting dragModel " << modelType << endl;

    auto cstrIter = dictionaryConstructorTablePtr_->cfind(modelType);

    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "Unknown dragModel " << modelType << nl
            << "Valid models: " << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }

    return autoPtr<dragModel>(cstrIter()(dict));
}


Foam::scalar Foam::cfdDem::dragModel::beta
(
    const scalar eps,
    const scalar d,
    const scalar magUr,
    const scalar rho,
    const scalar mu
) const
{
    const scalar Vp = constant::mathematical::pi/6*d*d*d;
    return coeff(eps, d, magUr, rho, mu)*(1 - eps)/Vp;
}


// ************************************************************************* //
