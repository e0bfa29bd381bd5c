"""CompuCell3D plugins and steppables this simulator does not implement yet.

The one place that lists them.  A name here gives the error "X is a CompuCell3D plugin
that is not implemented yet" (collected as a not-implemented item, see
``ModelErrors.not_implemented``), instead of "unknown plugin".  It is the to-do list: when a
plugin gets a descriptor (cpm/model/plugins/), delete its name here (a test checks the two
lists do not overlap).

Values are the feature name reported (aliases map to their main plugin).
Names taken from CompuCell3D 4.8.0's plugin/steppable registrations.
"""
from __future__ import annotations

NOT_IMPLEMENTED_PLUGINS: dict[str, str] = {
    # used by the protocell model: parsers to come
    # the rest of CompuCell3D
    "CellBoundaryTracker": "CellBoundaryTracker",
    "CellTypeMonitor": "CellTypeMonitor",
    "ChemotaxisDicty": "ChemotaxisDicty",
    "ConnectivityLocalFlex": "ConnectivityLocalFlex",
    "CurvatureCalculator": "CurvatureCalculator",
    "Mitosis": "Mitosis",
    "MitosisSimple": "MitosisSimple",
    "OrientedGrowth2": "OrientedGrowth2",
    "Polarization23": "Polarization23",
    "SecretionLocalFlex": "SecretionLocalFlex",
}

NOT_IMPLEMENTED_STEPPABLES: dict[str, str] = {
    "AdvectionDiffusionSolverFE": "AdvectionDiffusionSolverFE",
    "CGALMeshDumper": "CGALMeshDumper",
    "CleaverMeshDumper": "CleaverMeshDumper",
    "DictyChemotaxisSteppable": "DictyChemotaxisSteppable",
    "DictyInitializer": "DictyInitializer",
    "DiffusionSolverFE_Implicit": "DiffusionSolverFE_Implicit",
    "FieldManager": "FieldManager",
    "FlexibleReactionDiffusionSolverFE": "FlexibleReactionDiffusionSolverFE",
    "FoamDataOutput": "FoamDataOutput",
    "Mitosis": "Mitosis",
    "ObjInitializer": "ObjInitializer",
    "PIFDumper": "PIFDumper",
    "ReactionDiffusionSolverFE_OpenCL_Implicit": "ReactionDiffusionSolverFE_OpenCL_Implicit",
    "ReactionDiffusionSolverFE_SavHog": "ReactionDiffusionSolverFE_SavHog",
}

# Plugins CompuCell3D loads in a plugin's init (``pluginManager.get`` in its ``init``), for
# the plugins above that are expected to get a parser soon.  A parser added for one of
# them must declare the same ``requires`` (tests/frontend/test_plugins.py checks every
# registered parser against this table), so ModelSpec.implicit/load_order stay right.
EXPECTED_REQUIRES: dict[str, tuple[str, ...]] = {
    "Volume": ("VolumeTracker",),
    "Surface": ("SurfaceTracker",),
    "CenterOfMass": ("VolumeTracker",),
    "MomentOfInertia": ("CenterOfMass",),
    "Secretion": ("CenterOfMass",),
    "FocalPointPlasticity": ("CenterOfMass",),
    "ExternalPotential": ("CenterOfMass",),
    "LengthConstraint": ("MomentOfInertia",),      # which loads CenterOfMass, which loads VolumeTracker
    "Chemotaxis": ("CenterOfMass",),
    "Connectivity": (),
    "ConnectivityGlobal": (),
    "Contact": (),
    "AdhesionFlex": (),
    "ContactLocalProduct": (),
    "ContactMultiCad": (),
    "ContactInternal": (),
    "ContactCompartment": (),
    "PolarizationVector": (),
    "CellOrientation": ("PolarizationVector", "CenterOfMass"),
    "ImplicitMotility": ("CenterOfMass",),
}
