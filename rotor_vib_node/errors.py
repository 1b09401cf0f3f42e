"""Errors that reach a user as one clear line.

The CLI and the node print them without a traceback.
"""


class RotorVibError(Exception):
    """Base class of every error this package reports to a user."""


class ConfigError(RotorVibError):
    """A configuration value is missing or invalid.

    ``source`` names the file (or parameter set) and ``field`` the dotted path of the bad entry, so
    the message reads ``config/gas_generator.yaml: shaft.sections[3].length_mm: expected a number >
    0, got -1``.
    """

    def __init__(self, source: str, field: str, problem: str):
        self.source = source
        self.field = field
        self.problem = problem
        where = f'{source}: {field}' if field else source
        super().__init__(f'{where}: {problem}')
