# SPDX-License-Identifier: MIT
"""The error of test data that cannot determine the constants of a test, and the warnings of a wheel-level fit
whose constants the data barely determine or that sits at an end of the equilibrium branch."""


class IdentificationError(ValueError):
    """Test data that cannot give the constants: the message says which data, and why (e.g. one plate width
    cannot separate kc and kphi; a column without a unit; a NaN at a named row)."""


class NotIdentifiableWarning(UserWarning):
    """A wheel-level calibration whose information matrix is near-singular: the data determine some combination
    of the fitted constants only poorly (the message names them); their covariance is then unreliable."""


class BranchEndWarning(NotIdentifiableWarning):
    """A wheel-level calibration whose estimate sits at an end of the equilibrium branch (a fold, the traction
    limit, ...) pinned by a data point: the message names the point and the end; no interval is given."""


__all__ = ["BranchEndWarning", "IdentificationError", "NotIdentifiableWarning"]
