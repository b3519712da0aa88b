"""The exceptions of ``dhm``: one base class, and subclasses that say what kind of input was wrong.

Every error the Rust core reports reaches Python as one of these (mapped in one place,
``crates/dhm-py/src/errors.rs``). The ones about a value also subclass ``ValueError`` (or
``LookupError``, ``IndexError``) so that generic handlers catch them.
"""


class DhmError(Exception):
    """Base class of every error raised by ``dhm``."""


class DataError(DhmError, ValueError):
    """A malformed data file or parameter: the message names the key (TOML, URDF, a dict)."""


class ShapeError(DhmError, ValueError):
    """An array of the wrong shape: the message names it with the expected and received shapes."""


class NonFiniteError(DhmError, ValueError):
    """A NaN or infinite input or state: the message names the quantity and the index."""


class UnknownNameError(DhmError, LookupError):
    """A frame, joint, body, posture or channel name the model does not have."""


class OutOfRangeError(DhmError, IndexError):
    """An index (a frame, a body, a handle) outside its range."""


class SimulationError(DhmError, RuntimeError):
    """A simulation step failed (a diverging state, a solver that did not finish)."""


__all__ = ["DhmError", "DataError", "ShapeError", "NonFiniteError", "UnknownNameError", "OutOfRangeError", "SimulationError"]
