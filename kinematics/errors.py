"""The package's exception and warning types: one root, ``KinematicsError``."""


class KinematicsError(ValueError):
    """Bad input to any function of the package.

    The message names the argument, what was expected and what was received.
    """


class URDFError(KinematicsError):
    """A URDF file or text that does not describe a valid robot model."""


class UnreachableError(KinematicsError):
    """A target that lies outside a robot's workspace."""


class GimbalLockWarning(UserWarning):
    """Euler angles requested at a singularity, where only one angle combination is defined."""


class CollisionWarning(UserWarning):
    """Collision geometry that could not be used as given (a missing mesh, an SRDF found but unreadable)."""
