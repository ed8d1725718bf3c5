"""The package's version, written once in pyproject.toml and read from the installed metadata."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sphsand")
except PackageNotFoundError:  # a source tree on sys.path without an install
    __version__ = "unknown"
