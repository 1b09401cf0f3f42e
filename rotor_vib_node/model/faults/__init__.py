"""Faults: the registry of fault types and the set of faults a simulation carries.

One module per family (:mod:`~rotor_vib_node.model.faults.base` says what a type owns):
:mod:`.bearing` (outer-race,
inner-race and ball spalls), :mod:`.unbalance` (blade loss, drift), :mod:`.damper` (oil loss,
damper wear, cracked centering spring), :mod:`.rub`, :mod:`.crack` (breathing).
``FAULT_TYPES`` maps the YAML ``type`` to its type.
"""

from .fault_set import (
    fault_cracks,
    fault_elements,
    fault_list_from_yaml,
    FAULT_TYPES,
    FaultFrame,
    FaultSet,
    FaultTruth,
    parse_fault,
    parse_faults,
    SHARED_FIELDS,
)

__all__ = [
    'fault_cracks',
    'fault_elements',
    'fault_list_from_yaml',
    'FAULT_TYPES',
    'FaultFrame',
    'FaultSet',
    'FaultTruth',
    'parse_fault',
    'parse_faults',
    'SHARED_FIELDS',
]
