"""The one exception family of sitrobot: the CLI turns any of these into a one-line message, exit 2."""


class SitrobotError(Exception):
    """Base class of every error sitrobot raises on purpose (bad input, bad spec, missing system parts)."""


class UsageError(SitrobotError, ValueError):
    """A user-supplied value (argument, file, spec entry) is invalid; the message names it."""


class RenderingUnavailableError(SitrobotError):
    """Off-screen OpenGL (EGL) could not be initialised on this machine."""
