"""The one exception family of sitrobot: the CLI turns any of these into a one-line message, exit 2.

Anything else that reaches the CLI is a bug of sitrobot's: it prints its traceback and asks to report it.
So code that refuses user input raises one of these, never a bare ValueError or KeyError.
"""


class SitrobotError(Exception):
    """Base class of every error sitrobot raises on purpose (bad input, bad spec, missing system parts)."""


class UsageError(SitrobotError, ValueError):
    """A user-supplied value (argument, file, spec entry) is invalid; the message names it."""


class RenderingUnavailableError(SitrobotError):
    """Off-screen OpenGL (EGL) could not be initialised on this machine."""


class OutputError(SitrobotError):
    """A file of the run could not be written (full disk, read-only folder...); the message names the
    file, the cause and what of the run is kept."""


class BackendError(SitrobotError):
    """The parallel or distributed workers could not run the trials (e.g. no Dask worker joined)."""
