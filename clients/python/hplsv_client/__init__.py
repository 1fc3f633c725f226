"""A client library for accessing hplsv"""

from importlib.metadata import PackageNotFoundError, version

from .client import AuthenticatedClient, Client
from .errors import ProblemError

try:
    __version__ = version("hplsv-client")
except PackageNotFoundError:  # imported from a source tree, not installed
    __version__ = "0+unknown"

__all__ = (
    "AuthenticatedClient",
    "Client",
    "ProblemError",
    "__version__",
)
