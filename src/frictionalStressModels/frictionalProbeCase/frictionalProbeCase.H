/*---------------------------------------------------------------------------*\
    vibroBed: a tiny twoPhaseEulerFoam set-up (a row of hex cells, two
              phases, laminar) in which a frictional-stress model can be
              evaluated at prescribed alpha, velocity gradient, Theta, d_p
              and rho_p.  Header-only; used by the frictionalCurves utility
              and the testFrictionalStressModels unit-test application
              (not compiled into the model library).
    License: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::vibroBed::frictionalProbeCase

Description
    Writes the case files into a scratch directory, builds the mesh from hex
    shapes, constructs a twoPhaseSystem with phases "particles" and "air",
    and sets alpha.particles per cell, U.particles = G & x (so that
    fvc::grad(U) is exactly G^T in every cell and on every face) and a
    registered Theta.particles field.

Usage
    \verbatim
        vibroBed::frictionalProbeCase probe(workDir, nCells, d, rho);
        probe.setAlpha(alphas);
        probe.setGradU(G);
        probe.setTheta(Theta);
        const phaseModel& phase = probe.particles();
    \endverbatim
\*---------------------------------------------------------------------------*/

#ifndef vibroBedFrictionalProbeCase_H
#define vibroBedFrictionalProbeCase_H

#include "fvCFD.H"
#include "twoPhaseSystem.H"
#include "phaseModel.H"
#include "cellModel.H"
#include "wallPolyPatch.H"
#include "OFstream.H"
#include "IFstream.H"
#include "IStringStream.H"
#include "uniformDimensionedFields.H"

namespace Foam
{
namespace vibroBed
{

class frictionalProbeCase
{
    // Private data

        fileName dir_;
        autoPtr<Time> runTimePtr_;
        autoPtr<fvMesh> meshPtr_;
        autoPtr<uniformDimensionedVectorField> gPtr_;
        autoPtr<twoPhaseSystem> fluidPtr_;
        autoPtr<volScalarField> ThetaPtr_;


    // Private member functions

        static void writeFile
        (
            const fileName& path,
            const word& className,
            const word& object,
            const std::string& body
        )
        {
            mkDir(path.path());
            OFstream os(path);
            os  << "FoamFile\n{\n    version 2.0;\n    format ascii;\n"
                << "    class " << className.c_str() << ";\n"
                << "    object " << object.c_str() << ";\n}\n\n"
                << body.c_str() << "\n";
        }

        static std::string str(const scalar x)
        {
            OStringStream os;
            os.precision(17);
            os << x;
            return os.str();
        }

        void writeCase(const scalar d, const scalar rho)
        {
            const fileName c(dir_/"constant");
            const fileName s(dir_/"system");
            const fileName z(dir_/"0");

            writeFile
            (
                s/"controlDict", "dictionary", "controlDict",
                "application none;\nstartFrom startTime;\nstartTime 0;\n"
                "stopAt endTime;\nendTime 1;\ndeltaT 1;\n"
                "writeControl timeStep;\nwriteInterval 1;\n"
                "runTimeModifiable false;\n"
            );
            writeFile
            (
                s/"fvSchemes", "dictionary", "fvSchemes",
                "ddtSchemes { default Euler; }\n"
                "gradSchemes { default Gauss linear; }\n"
                "divSchemes { default none; }\n"
                "laplacianSchemes { default Gauss linear corrected; }\n"
                "interpolationSchemes { default linear; }\n"
                "snGradSchemes { default corrected; }\n"
            );
            writeFile
            (
                s/"fvSolution", "dictionary", "fvSolution",
                "solvers {}\nPIMPLE {}\n"
            );

            const std::string thermo
            (
                "thermoType\n{\n    type heRhoThermo;\n"
                "    mixture pureMixture;\n    transport const;\n"
                "    thermo hConst;\n    equationOfState rhoConst;\n"
                "    specie specie;\n    energy sensibleInternalEnergy;\n}\n"
            );
            writeFile
            (
                c/"thermophysicalProperties.particles", "dictionary",
                "thermophysicalProperties.particles",
                thermo
              + "mixture\n{\n    specie { molWeight 100; }\n"
                "    equationOfState { rho " + str(rho) + "; }\n"
                "    thermodynamics { Cp 840; Hf 0; }\n"
                "    transport { mu 0; Pr 1; }\n}\n"
            );
            writeFile
            (
                c/"thermophysicalProperties.air", "dictionary",
                "thermophysicalProperties.air",
                thermo
              + "mixture\n{\n    specie { molWeight 28.9; }\n"
                "    equationOfState { rho 1.2; }\n"
                "    thermodynamics { Cp 1007; Hf 0; }\n"
                "    transport { mu 1.8e-05; Pr 0.7; }\n}\n"
            );
            writeFile
            (
                c/"phaseProperties", "dictionary", "phaseProperties",
                "phases (particles air);\n"
                "particles\n{\n    diameterModel constant;\n"
                "    constantCoeffs { d " + str(d) + "; }\n"
                "    residualAlpha 1e-6;\n}\n"
                "air\n{\n    diameterModel constant;\n"
                "    constantCoeffs { d 1; }\n    residualAlpha 0;\n}\n"
                "blending { default { type none; continuousPhase air; } }\n"
                "sigma ( (particles and air) 0 );\n"
                "aspectRatio ();\ndrag ();\nvirtualMass ();\n"
                "heatTransfer ();\nlift ();\nwallLubrication ();\n"
                "turbulentDispersion ();\npMin 1e4;\n"
            );
            writeFile
            (
                c/"turbulenceProperties.particles", "dictionary",
                "turbulenceProperties.particles", "simulationType laminar;\n"
            );
            writeFile
            (
                c/"turbulenceProperties.air", "dictionary",
                "turbulenceProperties.air", "simulationType laminar;\n"
            );

            auto scalarFieldFile = [&]
            (
                const word& name, const std::string& dims,
                const std::string& value, const std::string& bc
            )
            {
                writeFile
                (
                    z/name, "volScalarField", name,
                    "dimensions " + dims + ";\ninternalField uniform "
                  + value + ";\nboundaryField\n{\n    walls { " + bc
                  + " }\n}\n"
                );
            };

            scalarFieldFile
            (
                "alpha.particles", "[0 0 0 0 0 0 0]", "0.55",
                "type zeroGradient;"
            );
            scalarFieldFile
            (
                "alpha.air", "[0 0 0 0 0 0 0]", "0.45", "type zeroGradient;"
            );
            scalarFieldFile
            (
                "T.particles", "[0 0 0 1 0 0 0]", "300", "type zeroGradient;"
            );
            scalarFieldFile
            (
                "T.air", "[0 0 0 1 0 0 0]", "300", "type zeroGradient;"
            );
            scalarFieldFile
            (
                "p", "[1 -1 -2 0 0 0 0]", "1e5",
                "type calculated; value uniform 1e5;"
            );

            for (const word phase : {"particles", "air"})
            {
                const word name("U." + phase);
                writeFile
                (
                    z/name, "volVectorField", name,
                    "dimensions [0 1 -1 0 0 0 0];\n"
                    "internalField uniform (0 0 0);\nboundaryField\n{\n"
                    "    walls { type fixedValue; value uniform (0 0 0); }\n}\n"
                );
            }

        }

        void writeMesh(const label nCells, const scalar h)
        {
            const label nx = nCells + 1;
            pointField points(4*nx);

            auto pointi = [nx](label i, label j, label k)
            {
                return i + nx*(j + 2*k);
            };

            for (label k = 0; k < 2; ++k)
            {
                for (label j = 0; j < 2; ++j)
                {
                    for (label i = 0; i < nx; ++i)
                    {
                        points[pointi(i, j, k)] = point(i*h, j*h, k*h);
                    }
                }
            }

            const cellModel& hex = cellModel::ref(cellModel::HEX);
            cellShapeList shapes(nCells);

            forAll(shapes, celli)
            {
                const label i = celli;
                labelList v(8);
                v[0] = pointi(i, 0, 0);
                v[1] = pointi(i + 1, 0, 0);
                v[2] = pointi(i + 1, 1, 0);
                v[3] = pointi(i, 1, 0);
                v[4] = pointi(i, 0, 1);
                v[5] = pointi(i + 1, 0, 1);
                v[6] = pointi(i + 1, 1, 1);
                v[7] = pointi(i, 1, 1);
                shapes[celli] = cellShape(hex, v);
            }

            polyMesh mesh
            (
                IOobject
                (
                    polyMesh::defaultRegion,
                    runTimePtr_->constant(),
                    runTimePtr_(),
                    IOobject::NO_READ,
                    IOobject::NO_WRITE
                ),
                std::move(points),
                shapes,
                faceListList(),
                wordList(),
                wordList(),
                "walls",
                wallPolyPatch::typeName,
                wordList()
            );

            mesh.removeFiles();
            mesh.write();
        }


public:

    // Static functions

        //- Built-in kineticTheoryCoeffs-style dictionary with the default
        //  coefficients of all vibroBed and upstream frictional models
        static dictionary defaultModelDict()
        {
            IStringStream is
            (
                "frictionalStressModel GuoBoyce;\n"
                "alphaMax 0.63;\n"
                "alphaMinFriction 0.5;\n"
                "GuoBoyceCoeffs { phi 28.5; }\n"
                "SrivastavaSundaresanCoeffs { Fr 0.05; r 2; s 5; phi 28.5; }\n"
                "SchaefferAlphaMaxCoeffs { phi 28.5; }\n"
                "JohnsonJacksonCoeffs"
                " { Fr 0.05; eta 2; p 5; phi 28.5; alphaDeltaMin 0.05; }\n"
                "JohnsonJacksonSchaefferCoeffs"
                " { Fr 0.05; eta 2; p 5; phi 28.5; alphaDeltaMin 0.05; }\n"
                "SchaefferCoeffs { phi 28.5; }\n"
            );
            dictionary dict(is);
            dict.name() = "builtInFrictionalDefaults";
            return dict;
        }

        //- Read a model dictionary file: a kineticTheoryCoeffs-style file,
        //  or a turbulenceProperties.<phase> file (RAS.kineticTheoryCoeffs
        //  is used), or a file holding a kineticTheoryCoeffs sub-dictionary
        static dictionary readModelDict(const fileName& file)
        {
            IFstream is(file);
            if (!is.good())
            {
                FatalErrorInFunction
                    << "cannot open model dictionary " << file
                    << exit(FatalError);
            }
            dictionary top(is);
            top.name() = file;

            if (top.found("RAS"))
            {
                return top.subDict("RAS").subDict("kineticTheoryCoeffs");
            }
            if (top.found("kineticTheoryCoeffs"))
            {
                return top.subDict("kineticTheoryCoeffs");
            }
            return top;
        }


    // Constructors

        //- Write the case in dir (created) and construct everything
        frictionalProbeCase
        (
            const fileName& dir,
            const label nCells,
            const scalar d,
            const scalar rho,
            const scalar h = 1e-3
        )
        :
            dir_(dir)
        {
            if (nCells < 1)
            {
                FatalErrorInFunction
                    << "need at least one cell, got " << nCells
                    << exit(FatalError);
            }

            mkDir(dir_);
            writeCase(d, rho);

            runTimePtr_.reset
            (
                new Time
                (
                    fileName(dir_.path()),
                    fileName(dir_.name()),
                    word("system"),
                    word("constant"),
                    false
                )
            );

            writeMesh(nCells, h);

            meshPtr_.reset
            (
                new fvMesh
                (
                    IOobject
                    (
                        fvMesh::defaultRegion,
                        runTimePtr_->timeName(),
                        runTimePtr_(),
                        IOobject::MUST_READ
                    )
                )
            );

            gPtr_.reset
            (
                new uniformDimensionedVectorField
                (
                    IOobject
                    (
                        "g",
                        runTimePtr_->constant(),
                        meshPtr_(),
                        IOobject::NO_READ,
                        IOobject::NO_WRITE
                    ),
                    dimensionedVector("g", dimAcceleration, vector(0, -9.81, 0))
                )
            );

            fluidPtr_.reset(new twoPhaseSystem(meshPtr_(), gPtr_().value()));
        }


    // Member Functions

        const fvMesh& mesh() const
        {
            return meshPtr_();
        }

        phaseModel& particles()
        {
            return fluidPtr_->phase1();
        }

        //- Set alpha.particles cell by cell (boundary: zero gradient)
        void setAlpha(const scalarField& alphas)
        {
            volScalarField& alpha = particles();
            alpha.primitiveFieldRef() = alphas;
            alpha.correctBoundaryConditions();
        }

        //- Set U.particles = G & x in cells and on faces
        void setGradU(const tensor& G)
        {
            volVectorField& U = particles().U();
            U.primitiveFieldRef() = (G & meshPtr_->C().primitiveField());

            forAll(U.boundaryField(), patchi)
            {
                U.boundaryFieldRef()[patchi] ==
                (
                    G & meshPtr_->C().boundaryField()[patchi]
                );
            }
        }

        //- Register (or reset) a uniform Theta.particles [m^2/s^2]
        void setTheta(const scalar Theta)
        {
            if (!ThetaPtr_.valid())
            {
                ThetaPtr_.reset
                (
                    new volScalarField
                    (
                        IOobject
                        (
                            IOobject::groupName("Theta", "particles"),
                            runTimePtr_->timeName(),
                            meshPtr_(),
                            IOobject::NO_READ,
                            IOobject::NO_WRITE
                        ),
                        meshPtr_(),
                        dimensionedScalar(sqr(dimVelocity), Zero)
                    )
                );
            }

            ThetaPtr_() == dimensionedScalar("Theta", sqr(dimVelocity), Theta);
        }

        //- Remove the registered Theta.particles (models then use 0)
        void clearTheta()
        {
            ThetaPtr_.clear();
        }
};


} // End namespace vibroBed
} // End namespace Foam

#endif
