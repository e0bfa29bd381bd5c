"""Descriptor: LengthConstraint (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("LengthConstraint", "cc3dml.plugins.length_constraint", term="cpm.energy.length_constraint",
           facade="steppables.facades.length_constraint:LengthConstraintPlugin", specs="LengthConstraintPlugin",
           attributes=("length_constraint_plugin", "lengthConstraintPlugin",
                       "length_constraint_local_flex_plugin", "lengthConstraintLocalFlexPlugin")),
)
