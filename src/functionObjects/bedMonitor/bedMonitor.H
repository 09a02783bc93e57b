/*---------------------------------------------------------------------------*\
    vibroBed: bedMonitor function object - pressure drop, bed height and
    solids inventory of a fluidized bed
    License: GPL-3.0-or-later

Class
    Foam::functionObjects::bedMonitor

Description
    Writes, at every write event of the function object, one line to
    postProcessing/<name>/<startTime>/bedMonitor.dat with

      p_bottom, p_top  area-weighted mean of p over the two patches [Pa]
                       (a kinematic p/rho times rhoInf)
      dp               p_bottom - p_top [Pa]
      Vs               solids volume    int alpha_s dV [m^3]
      Ms               solids mass      int rho_s alpha_s dV [kg]
      hInventory       Vs/(alphaBed A_bottom): height of a packed bed of
                       fraction alphaBed holding the same solids [m]
      hThreshold       height above the bottom patch of the highest cell
                       centre with alpha_s > alphaThreshold [m]

    Heights are measured along "direction" (default -g/|g| from constant/g)
    from the area-weighted mean position of the bottom patch.  A_bottom is
    the area of the bottom patch (for 2-D meshes it includes the depth, as
    the cell volumes do).

    For a CFD-DEM solver whose only phase-fraction field is the gas (void)
    fraction and whose pressure is kinematic, set alphaIsGasFraction and
    rhoInf: the solids fraction is then 1 - alpha.

Usage
    \verbatim
    bed
    {
        type            bedMonitor;
        libs            (vibroBedFunctionObjects);
        bottomPatch     inlet;                  // distributor
        topPatch        outlet;                 // free board / outlet
        p               p;                      // optional, default p
        alpha           alpha.particles;        // solids fraction
        rho             thermo:rho.particles;   // optional density field
        // rhoValue     2500;                   // ... or a constant [kg/m^3]
        alphaBed        0.55;                   // packed fraction, (0, 1]
        alphaThreshold  0.3;                    // optional, default alphaBed/2
        direction       (0 1 0);                // optional, default -g/|g|
        writeControl    timeStep;
        writeInterval   1;
    }
    \endverbatim
    CFD-DEM (vibratedCfdDemFoam: voidfraction, kinematic p):
    \verbatim
    bed
    {
        type                bedMonitor;
        libs                (vibroBedFunctionObjects);
        bottomPatch         inlet;
        topPatch            outlet;
        alpha               voidfraction;
        alphaIsGasFraction  true;       // solids fraction = 1 - alpha
        rhoInf              1.2;        // p is p/rho_gas [m^2/s^2]
        rhoValue            2500;       // particle density [kg/m^3]
        alphaBed            0.58;
        direction           (0 1 0);
    }
    \endverbatim
    If neither rho nor rhoValue is given, the field thermo:rho.<phase> is
    used, <phase> being the group of the alpha field name.

SourceFiles
    bedMonitor.C

\*---------------------------------------------------------------------------*/

#ifndef vibroBed_functionObjects_bedMonitor_H
#define vibroBed_functionObjects_bedMonitor_H

#include "fvMeshFunctionObject.H"
#include "writeFile.H"
#include "vector.H"

namespace Foam
{
namespace functionObjects
{

class bedMonitor
:
    public fvMeshFunctionObject,
    public writeFile
{
    // Settings

        label bottomPatchi_;
        label topPatchi_;
        word pName_;
        word alphaName_;
        word rhoName_;
        scalar rhoValue_;
        bool alphaIsGasFraction_;
        scalar rhoInf_;
        scalar alphaBed_;
        scalar alphaThreshold_;
        vector direction_;

    // Private member functions

        //- Area-weighted mean of the patch values of a field
        scalar patchAverage(const label patchi, const word& fieldName) const;

        void writeFileHeader(Ostream& os);

public:

    TypeName("bedMonitor");

    bedMonitor
    (
        const word& name,
        const Time& runTime,
        const dictionary& dict
    );

    bedMonitor(const bedMonitor&) = delete;
    void operator=(const bedMonitor&) = delete;

    virtual ~bedMonitor() = default;

    virtual bool read(const dictionary& dict);

    //- Nothing to do between writes
    virtual bool execute();

    //- Evaluate and write one line
    virtual bool write();
};

} // End namespace functionObjects
} // End namespace Foam

#endif
