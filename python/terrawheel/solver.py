# SPDX-License-Identifier: MIT
"""The Solver: one wheel on one terrain, solved at any operating point (slip, load, peripheral speed)."""

from . import _core
from ._core import Sensitivities
from .sweep import SweepResult, describe_inputs


class _ReadOnly:
    """A read-only view of a Solver's wheel, terrain or options: assignment raises and says what to do instead."""

    __slots__ = ("_value", "_what")

    def __init__(self, value, what):
        object.__setattr__(self, "_value", value)
        object.__setattr__(self, "_what", what)

    def __getattr__(self, name):
        return getattr(object.__getattribute__(self, "_value"), name)

    def __setattr__(self, name, value):
        raise AttributeError(
            f"Solver.{self._what} is read-only: build a new Solver with the changed {self._what}"
            + (" (load and peripheral speed can also be passed to solve(), try_solve(), solve_batch())"
               if self._what == "wheel" else "")
        )

    def __eq__(self, other):
        return self._value == (other._value if isinstance(other, _ReadOnly) else other)

    def __repr__(self):
        return repr(self._value)

    def copy(self):
        """A modifiable copy of the value."""
        return type(self._value).from_dict(self._value.to_dict())

    # copy.copy, copy.deepcopy and pickle give the plain value, modifiable: the view belongs to its Solver
    def __copy__(self):
        return self.copy()

    def __deepcopy__(self, memo):
        return self.copy()

    def __reduce__(self):
        value = object.__getattribute__(self, "_value")
        return _from_dict, (type(value), value.to_dict())


def _from_dict(cls, fields):
    """Unpickles a read-only view as its plain value."""
    return cls.from_dict(fields)


class Solver:
    """Solves the driven-wheel equilibrium of one wheel on one terrain.

    Every call returns the state of the equilibrium branch (followed in slip from the rest state at the call's
    load and peripheral speed) at its operating point, whatever was solved before; each call starts from the
    previous solution when it is near, so a simulator's calls are cheap. Calls on one Solver from several
    threads are serialised; sweeps and batches build their own solvers.

    Parameters
    ----------
    wheel : Wheel
    terrain : Terrain
    options : ModelOptions, optional
        Readings of the paper's ambiguities; the defaults of docs/model.md.
    numerics : NumericalOptions, optional
        Quadrature and solver settings.

    Raises
    ------
    ValueError
        If any parameter is invalid.
    """

    def __init__(self, wheel, terrain, options=_core.ModelOptions(), numerics=_core.NumericalOptions()):
        self._core = _core.Solver(wheel, terrain, options, numerics)  # copies: the defaults are never shared

    @property
    def wheel(self):
        """Wheel: the wheel (read-only); its load and peripheral speed are the defaults of every call."""
        return _ReadOnly(self._core.wheel, "wheel")

    @property
    def terrain(self):
        """Terrain: the terrain (read-only)."""
        return _ReadOnly(self._core.terrain, "terrain")

    @property
    def options(self):
        """ModelOptions: the readings of the paper (read-only)."""
        return _ReadOnly(self._core.options, "options")

    @property
    def numerics(self):
        """NumericalOptions: the numerical settings (read-only)."""
        return _ReadOnly(self._core.numerics, "numerics")

    def solve(self, slip, load=None, peripheral_speed=None, sensitivities=Sensitivities.NONE):
        """The equilibrium at one operating point.

        Parameters
        ----------
        slip : float
            Signed slip i = (R omega - V) / max(V, R omega) in [-1, 1): driving 1 - V/(R omega) >= 0 (the
            paper's i_d), braking R omega/V - 1 < 0 (the skid); -1 is the locked wheel (docs/model.md, "Braking").
        load : float, optional
            Axle load W [N]; the wheel's load if omitted.
        peripheral_speed : float, optional
            Reference speed u = max(V, R omega) [m/s], held fixed along the slip axis: the peripheral speed
            R omega when driving, the travel speed V when braking; the wheel's if omitted.
        sensitivities : Sensitivities, default NONE
            OPERATING_POINT adds d(output)/d(slip, load, peripheral speed) to the Result (no extra cost),
            ALL also the derivatives with respect to the 15 terrain constants (`Result.derivative`).

        Returns
        -------
        Result

        Raises
        ------
        ValueError
            For a slip outside [-1, 1) or NaN, or a load or speed that is not finite and > 0.
        NoEquilibriumError
            Past the end of the equilibrium branch (its `reason` says how it ends) or without a branch.
        SolverError
            When the nonlinear solver fails otherwise, or the solve reaches ``numerics.max_evaluations``.
        """
        return self._core.solve(slip, load, peripheral_speed, sensitivities)

    def try_solve(self, slip, load=None, peripheral_speed=None, sensitivities=Sensitivities.NONE):
        """As `solve`, but never raises for a failed solve: its status and reason say why.

        Returns
        -------
        Result
            With ``status`` CONVERGED, or how it failed (``reason``, ``last_solved_slip``) and NaN values.
        """
        return self._core.try_solve(slip, load, peripheral_speed, sensitivities)

    def solve_motion(self, travel_speed, angular_velocity, load=None, sensitivities=Sensitivities.NONE,
                     low_speed=_core.default_low_speed):
        """The wheel in motion, what a simulator has each step (docs/model.md, "The wheel in motion").

        The slip is the signed ``slip_ratio(V, R omega)``, solved at the reference speed u = max(|V|, |R omega|)
        (``Result.peripheral_speed``); ``Result.speed`` is V. Reversing (V + R omega < 0) is the mirrored
        forward motion: td, alpha, qd and driving_force change sign, every other output is the mirrored
        motion's. Below u = `low_speed` the static state is blended with the rolling state at u = low_speed
        and the slip (R omega - V)/low_speed, with weight u/low_speed (``Warning.LOW_SPEED``): continuous through
        rest, and at V = omega = 0 the static state itself.

        Parameters
        ----------
        travel_speed : float
            V [m/s], signed.
        angular_velocity : float
            omega [rad/s], signed.
        load : float, optional
            Axle load W [N]; the wheel's load if omitted.
        sensitivities : Sensitivities, default NONE
            Not NONE: ``derivative(output, 'travel_speed')``, ``'angular_velocity'`` and ``'load'``, exact
            (below `low_speed` the slip, peripheral-speed and terrain columns are NaN).
        low_speed : float, default default_low_speed (1 mm/s)
            v_eps [m/s] of the low-speed treatment.

        Returns
        -------
        Result

        Raises
        ------
        ValueError
            For a non-finite speed, a load or low_speed not finite and > 0, speeds of opposite signs beyond
            the low-speed band, or a wheel spinning in place (V = 0, R omega >= low_speed: slip 1).
        NoEquilibriumError
            Past the end of the equilibrium branch.
        SolverError
            When the nonlinear solver fails otherwise.
        """
        return self._core.solve_motion(travel_speed, angular_velocity, load, sensitivities, low_speed)

    def try_solve_motion(self, travel_speed, angular_velocity, load=None, sensitivities=Sensitivities.NONE,
                         low_speed=_core.default_low_speed):
        """As `solve_motion`, but never raises: the Result's status and reason say why it failed."""
        return self._core.try_solve_motion(travel_speed, angular_velocity, load, sensitivities, low_speed)

    def solve_towed(self, travel_speed=None, load=None, sensitivities=Sensitivities.NONE):
        """The towed (free-rolling) wheel: the state of the branch with Qd = 0 (docs/model.md, "The towed wheel").

        Found by Newton's method in slip with the exact dQd/dslip, safeguarded by a bracket; the reference speed
        follows the slip (u = V braking, V / (1 - i) driving). Its rolling resistance is ``-result.td``.

        Parameters
        ----------
        travel_speed : float, optional
            V [m/s], > 0; the wheel's peripheral speed if omitted.
        load : float, optional
            Axle load W [N]; the wheel's load if omitted.
        sensitivities : Sensitivities, default NONE

        Returns
        -------
        Result

        Raises
        ------
        ValueError
            For a speed or load that is not finite and > 0, or where the slip the state lies at is not available.
        NoEquilibriumError
            Where the branch ends before Qd reaches 0.
        """
        return self._core.solve_towed(travel_speed, load, sensitivities)

    def try_solve_towed(self, travel_speed=None, load=None, sensitivities=Sensitivities.NONE):
        """As `solve_towed`, but never raises: the Result's status and reason say why it failed."""
        return self._core.try_solve_towed(travel_speed, load, sensitivities)

    def static_state(self, load=None, sensitivities=Sensitivities.NONE):
        """The static state (V = omega = 0): the wheel pressed into the soil at `load` without rolling.

        theta_f = theta_r, no force along the ground and no torque, sinkage s = s0 = R(1 - cos theta_f)
        (docs/model.md, "The static state"). With `sensitivities`, the derivatives with respect to the load.

        Raises
        ------
        ValueError
            For a load that is not finite and > 0.
        NoEquilibriumError
            Where the soil cannot carry the load (SINKS_PAST_RADIUS).
        """
        return self._core.static_state(load, sensitivities)

    def reset(self):
        """Forget the previous solution and the branch: the next call does what it would do on a new Solver."""
        self._core.reset()

    def distribution(self, result, points=101):
        """Stresses of a converged result along the rim.

        Parameters
        ----------
        result : Result
            A converged result of this solver's problem.
        points : int, default 101
            Number of angles, evenly spaced from -theta_r to theta_f, in [2, 1000000].

        Returns
        -------
        dict of numpy.ndarray
            theta [rad], sigma, tau, p, q [Pa], delta [rad], d [m], jd [m], vp [m/s].

        Raises
        ------
        ValueError
            If the result did not converge, is not an equilibrium of this solver's problem, or `points` is out
            of range.
        """
        return self._core.distribution(result, points)

    def evaluate(self, slip, theta_f, theta_r, td, load=None, peripheral_speed=None):
        """Forces and residuals at a trial state, for tests and diagnostics.

        Parameters
        ----------
        slip : float
            Slip ratio i_d.
        theta_f, theta_r : float
            Entry and exit angles [rad].
        td : float
            Effective driving force Td [N].
        load, peripheral_speed : float, optional
            Axle load W [N] and R omega [m/s]; the wheel's if omitted.

        Returns
        -------
        dict
            'domain' (Domain), 'load' (W from the stresses), 'torque', 'ground_slip', 'slip_sinkage', 's0',
            'u0', 'sinkage', 'compaction', 'ed0', 'ed', 'theta_ed', 'td_model' (SI) and 'residual' (3 floats).
        """
        return self._core.evaluate(slip, theta_f, theta_r, td, load, peripheral_speed)

    def sweep(self, slips, threads=None, sensitivities=Sensitivities.NONE, progress=None):
        """Solve every slip at the wheel's load and peripheral speed, on several threads with the serial result.

        The branch is followed once up to the largest slip and down to the smallest, then every point is solved
        from it; a slip past an end costs a lookup.

        Parameters
        ----------
        slips : array_like
            1-D array of signed slips (see `solve`); a point outside [-1, 1) (NaN and inf included) is marked
            ``Status.INVALID_INPUT`` and the others are still solved.
        threads : int, optional
            Worker threads (1 = serial); all hardware threads if omitted.
        sensitivities : Sensitivities, default NONE
            As for `solve`; the SweepResult then has `derivative`.
        progress : callable, optional
            Called as ``progress(done, total)``.

        Returns
        -------
        SweepResult
            With the optimum slip (argmax E4) and the largest Td.

        Raises
        ------
        TypeError, ValueError
            If `slips` is not a 1-D array of numbers.
        """
        return SweepResult(self._core.sweep(slips, threads, sensitivities, progress), self._inputs())

    def solve_batch(self, slips, loads, peripheral_speeds=None, threads=None, sensitivities=Sensitivities.NONE,
                    progress=None):
        """Solve independent operating points, e.g. all wheels of a fleet.

        Parameters
        ----------
        slips, loads : array_like
            1-D arrays of equal length of slip ratios and axle loads [N]; an invalid point is marked
            ``Status.INVALID_INPUT``.
        peripheral_speeds : array_like, optional
            R omega of each point [m/s]; the wheel's if omitted.
        threads : int, optional
            Worker threads (1 = serial); all hardware threads if omitted.
        sensitivities : Sensitivities, default NONE
            As for `solve`.
        progress : callable, optional
            Called as ``progress(done, total)`` after each chunk of points.

        Returns
        -------
        SweepResult
            With ``optimum`` and ``td_max`` None.

        Raises
        ------
        TypeError, ValueError
            If an input is not a 1-D array of numbers or the lengths differ.
        """
        return SweepResult(self._core.solve_batch(slips, loads, peripheral_speeds, threads, sensitivities, progress),
                           self._inputs())

    def __repr__(self):
        return f"Solver(wheel={self.wheel!r}, terrain={self.terrain!r}, options={self.options!r}, numerics={self.numerics!r})"

    def _inputs(self):
        return describe_inputs(self._core.wheel, self._core.terrain, self._core.options, self._core.numerics)


__all__ = ["Solver"]
