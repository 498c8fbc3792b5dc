"""Subcommands of the ``fuzzywing`` CLI, one module each (discovered by :mod:`fuzzywing.cli`).

A module here defines ``register(subparsers) -> None`` that adds its parser and sets
``func=callable(args) -> int`` with :meth:`argparse.ArgumentParser.set_defaults`.
"""
