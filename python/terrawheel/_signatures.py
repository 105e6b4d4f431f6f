# SPDX-License-Identifier: MIT
"""Module-level functions of the compiled core as Python functions of the module that exports them.

help() shows a compiled function as a method of pybind11's function record, and stub generators and IDEs read it
less well; `public(f)` is a one-line Python function that calls f, with f's name, docstring and signature (the
core gives each function a text signature). Methods keep their compiled form: Solver and TabulatedWheel are
Python classes already, and their hot paths call the core directly.
"""

import functools
import inspect
import sys


def public(compiled):
    """A Python function calling `compiled` with its arguments, named and documented as it is."""

    def call(*args, **kwargs):
        return compiled(*args, **kwargs)

    functools.update_wrapper(call, compiled)
    del call.__wrapped__  # help() and inspect read the signature below, not the compiled function
    call.__signature__ = inspect.signature(compiled)
    call.__module__ = sys._getframe(1).f_globals["__name__"]
    call.__qualname__ = compiled.__name__
    return call
