"""Single source of the distribution's version (read by pyproject and ``fuzzywing.__version__``)."""

__version__ = "0.1.0"
