# SPDX-License-Identifier: MIT
"""The error of test data that cannot determine the constants of a test."""


class IdentificationError(ValueError):
    """Test data that cannot give the constants: the message says which data, and why (e.g. one plate width
    cannot separate kc and kphi; a column without a unit; a NaN at a named row)."""


__all__ = ["IdentificationError"]
