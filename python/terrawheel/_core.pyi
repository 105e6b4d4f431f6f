# SPDX-License-Identifier: MIT
"""Type stubs of the compiled core terrawheel._core."""

import enum
from typing import Any, Callable, ClassVar, Dict, Mapping, NamedTuple, Optional, Tuple

import numpy as np
import numpy.typing as npt

_Float = npt.ArrayLike  # a float or an array_like: the laws are vectorised

__version__: str
units: Any  # submodule: the conversions of terrawheel.units
presets: Any  # submodule: the paper's case of terrawheel.presets

class _Laws:  # the submodule laws: the plate-test laws of eqs. 17, 19, 23 (terrawheel/laws.hpp)
    @staticmethod
    def size_effect(kc: _Float, kphi: _Float, b: _Float) -> Any: ...
    @staticmethod
    def velocity_factor(v: _Float, lam: _Float, kappa: _Float, v0: _Float) -> Any: ...
    @staticmethod
    def loading_pressure(z: _Float, k: _Float, n: _Float, factor: _Float = 1.0) -> Any: ...
    @staticmethod
    def unloading_pressure(z: _Float, z_max: _Float, p_max: _Float, k2: _Float, n2: _Float) -> Any: ...
    @staticmethod
    def shear_fraction(j: _Float, a: _Float) -> Any: ...
    @staticmethod
    def shear_stress(j: _Float, sigma: _Float, ca: _Float, tan_phi: _Float, a: _Float) -> Any: ...
    @staticmethod
    def slip_sinkage(j: _Float, p: _Float, c0: _Float, c1: _Float, c2: _Float) -> Any: ...

laws: _Laws

class NoEquilibriumError(RuntimeError):
    reason: Optional[str]
    slip: float
    last_solved_slip: float

class SolverError(RuntimeError):
    flag: int
    message: str

class TableFileError(OSError): ...

class Wheel:
    fields: ClassVar[Tuple[str, ...]]
    units: ClassVar[Dict[str, str]]
    paper_units: ClassVar[Dict[str, str]]
    load: float
    radius: float
    width: float
    peripheral_speed: float
    def __init__(
        self,
        *,
        load: float,
        radius: float,
        width: float,
        peripheral_speed: float,
    ) -> None: ...
    def to_dict(self) -> Dict[str, float]: ...
    @classmethod
    def from_dict(cls, mapping: Mapping[str, float]) -> Wheel: ...
    def validate(self) -> None: ...

class Terrain:
    fields: ClassVar[Tuple[str, ...]]
    units: ClassVar[Dict[str, str]]
    paper_units: ClassVar[Dict[str, str]]
    kc1: float
    kphi1: float
    n1: float
    kc2: float
    kphi2: float
    n2: float
    lam: float
    kappa: float
    v0: float
    ca: float
    tan_phi: float
    a: float
    c0: float
    c1: float
    c2: float
    rate_speed_min: float
    rate_speed_max: float
    def __init__(
        self,
        *,
        kc1: float,
        kphi1: float,
        n1: float,
        kc2: float,
        kphi2: float,
        n2: float,
        lam: float,
        kappa: float,
        v0: float,
        ca: float,
        tan_phi: float,
        a: float,
        c0: float,
        c1: float,
        c2: float,
        rate_speed_min: float = ...,
        rate_speed_max: float = ...,
    ) -> None: ...
    def to_dict(self) -> Dict[str, float]: ...
    @classmethod
    def from_dict(cls, mapping: Mapping[str, float]) -> Terrain: ...
    def validate(self) -> None: ...

class SwitchPoint(enum.Enum):
    MAX_DEFORMATION = 0
    BOTTOM_DEAD_CENTRE = 1
    MAX_STRESS = 2

class VelocityEffect(enum.Enum):
    LOADING_ONLY = 0
    LOADING_AND_UNLOADING = 1

class SlipSinkage(enum.Enum):
    INTEGRAL = 0
    LITERAL_SUM = 1

class CompactionSpeed(enum.Enum):
    DEPTH_FROM_SURFACE = 0
    LITERAL = 1
    NONE = 2

class CompactionFactor(enum.Enum):
    DIRECT = 0
    INVERTED = 1

class RutPlate(enum.Enum):
    CONTACT_LENGTH = 0
    WHEEL_ADVANCE = 1

class EccentricityMoment(enum.Enum):
    VERTICAL_TRACTION = 0
    LITERAL = 1

class ResultantAngle(enum.Enum):
    FROM_ECCENTRICITY = 0
    MOMENT_BALANCE = 1
    ZERO = 2

class CorrectedEntry(enum.Enum):
    WHEEL_DEPTH = 0
    LITERAL = 1

class SkidSinkage(enum.Enum):
    MAGNITUDE = 0
    NONE = 1

class BrakingEfficiency(enum.Enum):
    AXLE_OVER_DRAWBAR = 0
    NO_INPUT = 1

class ModelOptions:
    fields: ClassVar[Tuple[str, ...]]
    switch_point: SwitchPoint
    velocity_effect: VelocityEffect
    slip_sinkage: SlipSinkage
    slip_sinkage_steps: int
    compaction_speed: CompactionSpeed
    compaction_factor: CompactionFactor
    rut_plate: RutPlate
    eccentricity_moment: EccentricityMoment
    resultant_angle: ResultantAngle
    corrected_entry: CorrectedEntry
    skid_sinkage: SkidSinkage
    braking_efficiency: BrakingEfficiency
    def __init__(
        self,
        *,
        switch_point: SwitchPoint = ...,
        velocity_effect: VelocityEffect = ...,
        slip_sinkage: SlipSinkage = ...,
        slip_sinkage_steps: int = 100,
        compaction_speed: CompactionSpeed = ...,
        compaction_factor: CompactionFactor = ...,
        rut_plate: RutPlate = ...,
        eccentricity_moment: EccentricityMoment = ...,
        resultant_angle: ResultantAngle = ...,
        corrected_entry: CorrectedEntry = ...,
        skid_sinkage: SkidSinkage = ...,
        braking_efficiency: BrakingEfficiency = ...,
    ) -> None: ...
    def to_dict(self) -> Dict[str, Any]: ...
    @classmethod
    def from_dict(cls, mapping: Mapping[str, Any]) -> ModelOptions: ...
    def validate(self) -> None: ...

class NumericalOptions:
    fields: ClassVar[Tuple[str, ...]]
    quadrature_nodes: int
    tolerance: float
    max_iterations: int
    max_evaluations: int
    def __init__(
        self,
        *,
        quadrature_nodes: int = 24,
        tolerance: float = 1e-11,
        max_iterations: int = 30,
        max_evaluations: int = 5000,
    ) -> None: ...
    def to_dict(self) -> Dict[str, Any]: ...
    @classmethod
    def from_dict(cls, mapping: Mapping[str, Any]) -> NumericalOptions: ...
    def validate(self) -> None: ...

class PaperSpeed(enum.Enum):
    PRINTED = 0
    ENERGY_CONSISTENT = 1

class Status(enum.IntEnum):
    CONVERGED = 0
    FOLD = 1
    TRACTION_LIMIT = 2
    CONTACT_VANISHES = 3
    SINKS_PAST_RADIUS = 4
    NO_REST_STATE = 5
    WORK_LIMIT = 6
    SOLVER_FAILURE = 7
    INVALID_INPUT = 8

class Warning(enum.IntFlag):
    RATE_LAW_EXTRAPOLATED = 1
    NO_INPUT_POWER = 2
    NO_COMPACTION = 4
    LOW_SPEED = 8
    REBOUND_EXCEEDS_SINKAGE = 16
    SINKAGE_FALLS_WITH_SLIP = 32

class Sensitivities(enum.Enum):
    NONE = 0
    OPERATING_POINT = 1
    ALL = 2

class Domain(enum.Enum):
    INSIDE = 0
    SINKS_PAST_RADIUS = 1
    OUTSIDE = 2

def status_text(status: Status) -> str: ...
def no_equilibrium(status: Status) -> bool: ...

min_entry_angle: float

default_low_speed: float

sweep_block: int
case_columns: Tuple[str, ...]

def solve_cases(
    wheel: Wheel,
    terrain: Terrain,
    options: ModelOptions,
    numerics: NumericalOptions,
    columns: Dict[str, npt.ArrayLike],
    threads: Optional[int] = None,
    sensitivities: Sensitivities = ...,
    progress: _Progress = None,
) -> Dict[str, Any]: ...

def slip_ratio(travel_speed: float, peripheral_speed: float) -> float: ...

class ResultField(NamedTuple):
    name: str
    unit: str
    symbol: str
    description: str

result_fields: Tuple[ResultField, ...]

class DiagnosticField(NamedTuple):
    name: str
    unit: str
    description: str

diagnostic_fields: Tuple[DiagnosticField, ...]
sensitivity_outputs: Tuple[str, ...]
sensitivity_parameters: Tuple[str, ...]
motion_parameters: Tuple[str, ...]

class Result:
    status: Status
    reason: str
    warnings: Warning
    residual: Tuple[float, float, float]
    iterations: int
    evaluations: int
    kinsol_flag: int
    last_solved_slip: float
    end_state: Tuple[float, float, float]
    end_qd: float
    end_s: float
    sensitivity: npt.NDArray[np.float64]
    motion_sensitivity: npt.NDArray[np.float64]
    converged: bool
    # one float per entry of result_fields
    slip: float
    load: float
    peripheral_speed: float
    theta_f: float
    theta_r: float
    theta_switch: float
    theta_n: float
    sigma_max: float
    td: float
    alpha: float
    qd: float
    driving_force: float
    lcd: float
    s0: float
    u0: float
    ss: float
    s: float
    wheel_sinkage: float
    ed0: float
    ed: float
    ld: float
    theta_ed: float
    e1: float
    e2: float
    e3: float
    e4: float
    energy_residual: float
    efficiency: float
    speed: float
    contact_length: float
    max_loading_speed: float
    def derivative(self, output: str, wrt: str) -> float: ...
    def to_dict(self) -> Dict[str, Any]: ...

_Progress = Optional[Callable[[int, int], object]]

class Solver:
    def __init__(
        self,
        wheel: Wheel,
        terrain: Terrain,
        options: ModelOptions = ...,
        numerics: NumericalOptions = ...,
    ) -> None: ...
    @property
    def wheel(self) -> Wheel: ...
    @property
    def terrain(self) -> Terrain: ...
    @property
    def options(self) -> ModelOptions: ...
    @property
    def numerics(self) -> NumericalOptions: ...
    def solve(
        self,
        slip: float,
        load: Optional[float] = None,
        peripheral_speed: Optional[float] = None,
        sensitivities: Sensitivities = ...,
    ) -> Result: ...
    def try_solve(
        self,
        slip: float,
        load: Optional[float] = None,
        peripheral_speed: Optional[float] = None,
        sensitivities: Sensitivities = ...,
    ) -> Result: ...
    def solve_motion(
        self,
        travel_speed: float,
        angular_velocity: float,
        load: Optional[float] = None,
        sensitivities: Sensitivities = ...,
        low_speed: float = ...,
    ) -> Result: ...
    def try_solve_motion(
        self,
        travel_speed: float,
        angular_velocity: float,
        load: Optional[float] = None,
        sensitivities: Sensitivities = ...,
        low_speed: float = ...,
    ) -> Result: ...
    def solve_towed(
        self, travel_speed: Optional[float] = None, load: Optional[float] = None, sensitivities: Sensitivities = ...
    ) -> Result: ...
    def try_solve_towed(
        self, travel_speed: Optional[float] = None, load: Optional[float] = None, sensitivities: Sensitivities = ...
    ) -> Result: ...
    def static_state(self, load: Optional[float] = None, sensitivities: Sensitivities = ...) -> Result: ...
    def reset(self) -> None: ...
    def distribution(self, result: Result, points: int = 101) -> Dict[str, npt.NDArray[np.float64]]: ...
    def evaluate(
        self,
        slip: float,
        theta_f: float,
        theta_r: float,
        td: float,
        load: Optional[float] = None,
        peripheral_speed: Optional[float] = None,
    ) -> Dict[str, Any]: ...
    def sweep(
        self,
        slips: npt.ArrayLike,
        threads: Optional[int] = None,
        sensitivities: Sensitivities = ...,
        progress: _Progress = None,
    ) -> Dict[str, Any]: ...
    def solve_batch(
        self,
        slips: npt.ArrayLike,
        loads: npt.ArrayLike,
        peripheral_speeds: Optional[npt.ArrayLike] = None,
        threads: Optional[int] = None,
        sensitivities: Sensitivities = ...,
        progress: _Progress = None,
    ) -> Dict[str, Any]: ...

class TableBox:
    fields: ClassVar[Tuple[str, ...]]
    units: ClassVar[Dict[str, str]]
    paper_units: ClassVar[Dict[str, str]]
    slip_min: float
    slip_max: float
    load_min: float
    load_max: float
    speed_min: float
    speed_max: float
    def __init__(
        self,
        *,
        slip_min: float = -1.0,
        slip_max: float = 0.6,
        load_min: float,
        load_max: float,
        speed_min: float,
        speed_max: float,
    ) -> None: ...
    def to_dict(self) -> Dict[str, float]: ...
    @classmethod
    def from_dict(cls, mapping: Mapping[str, float]) -> TableBox: ...
    def validate(self) -> None: ...

class TableResolution:
    fields: ClassVar[Tuple[str, ...]]
    slip_intervals: int
    load_nodes: int
    speed_nodes: int
    load_panels: int
    speed_panels: int
    def __init__(
        self,
        *,
        slip_intervals: int = 48,
        load_nodes: int = 7,
        speed_nodes: int = 7,
        load_panels: int = 1,
        speed_panels: int = 1,
    ) -> None: ...
    def to_dict(self) -> Dict[str, int]: ...
    @classmethod
    def from_dict(cls, mapping: Mapping[str, int]) -> TableResolution: ...
    def validate(self) -> None: ...

class TabulatedWheel:
    @staticmethod
    def build(
        solver: Solver, box: TableBox, resolution: TableResolution = ..., threads: int = 1
    ) -> TabulatedWheel: ...
    @staticmethod
    def load(path: str) -> TabulatedWheel: ...
    def save(self, path: str) -> None: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: bytes) -> TabulatedWheel: ...
    def evaluate(
        self,
        slips: npt.NDArray[np.float64],
        loads: npt.NDArray[np.float64],
        peripheral_speeds: npt.NDArray[np.float64],
        threads: Optional[int] = None,
    ) -> Dict[str, npt.NDArray[Any]]: ...
    def towed(
        self,
        travel_speeds: npt.NDArray[np.float64],
        loads: npt.NDArray[np.float64],
        threads: Optional[int] = None,
    ) -> Dict[str, npt.NDArray[Any]]: ...
    def top_slip(self, load: float, peripheral_speed: float) -> float: ...
    def bottom_slip(self, load: float, peripheral_speed: float) -> float: ...
    @property
    def wheel(self) -> Wheel: ...
    @property
    def terrain(self) -> Terrain: ...
    @property
    def options(self) -> ModelOptions: ...
    @property
    def numerics(self) -> NumericalOptions: ...
    @property
    def box(self) -> TableBox: ...
    @property
    def resolution(self) -> TableResolution: ...
    @property
    def end(self) -> Status: ...
    @property
    def braked_end(self) -> Status: ...
    @property
    def load_points(self) -> int: ...
    @property
    def speed_points(self) -> int: ...
    @property
    def slip_nodes(self) -> int: ...

# Bekker-Wong soils and the Wong-Reece wheel (wong_reece.cpp; docs/soils.md, docs/wong_reece.md)

class BekkerSoil:
    fields: ClassVar[Tuple[str, ...]]
    units: ClassVar[Dict[str, str]]
    paper_units: ClassVar[Dict[str, str]]
    n: float
    kc: float
    kphi: float
    cohesion: float
    friction_angle: float
    shear_deformation_modulus: float
    def __init__(
        self,
        *,
        n: float,
        kc: float,
        kphi: float,
        cohesion: float,
        friction_angle: float,
        shear_deformation_modulus: float,
    ) -> None: ...
    def to_dict(self) -> Dict[str, float]: ...
    @classmethod
    def from_dict(cls, mapping: Mapping[str, float]) -> BekkerSoil: ...
    def validate(self) -> None: ...

class ReeceSoil:
    fields: ClassVar[Tuple[str, ...]]
    units: ClassVar[Dict[str, str]]
    paper_units: ClassVar[Dict[str, str]]
    n: float
    k1: float
    k2: float
    cohesion: float
    friction_angle: float
    shear_deformation_modulus: float
    def __init__(
        self,
        *,
        n: float,
        k1: float,
        k2: float,
        cohesion: float,
        friction_angle: float,
        shear_deformation_modulus: float,
    ) -> None: ...
    def to_dict(self) -> Dict[str, float]: ...
    @classmethod
    def from_dict(cls, mapping: Mapping[str, float]) -> ReeceSoil: ...
    def validate(self) -> None: ...

class SkidTransition(enum.Enum):
    SLIP_MAGNITUDE = 0
    CONSTANT = 1

class WongReeceOptions:
    fields: ClassVar[Tuple[str, ...]]
    c1: float
    c2: float
    rear_angle_ratio: float
    skid_transition: SkidTransition
    quadrature_nodes: int
    def __init__(
        self,
        *,
        c1: float = 0.43,
        c2: float = 0.32,
        rear_angle_ratio: float = 0.0,
        skid_transition: SkidTransition = ...,
        quadrature_nodes: int = 32,
    ) -> None: ...
    def to_dict(self) -> Dict[str, Any]: ...
    @classmethod
    def from_dict(cls, mapping: Mapping[str, Any]) -> WongReeceOptions: ...
    def validate(self) -> None: ...

wong_reece_outputs: Tuple[str, ...]
wong_reece_fields: Tuple[ResultField, ...]

class WongReeceResult:
    slip: float
    load: float
    theta_f: float
    theta_m: float
    theta_r: float
    sigma_max: float
    td: float
    qd: float
    driving_force: float
    lcd: float
    wheel_sinkage: float
    s: float
    status: Status
    reason: str
    iterations: int
    converged: bool
    sensitivity: Any

class WongReeceBekker:
    sensitivity_parameters: ClassVar[Tuple[str, ...]]
    wheel: Wheel
    soil: BekkerSoil
    options: WongReeceOptions
    def __init__(self, wheel: Wheel, soil: BekkerSoil, options: WongReeceOptions = ...) -> None: ...
    def try_solve(self, slip: float, load: Optional[float] = None,
                  sensitivities: Sensitivities = ...) -> WongReeceResult: ...
    def solve(self, slip: float, load: Optional[float] = None,
              sensitivities: Sensitivities = ...) -> WongReeceResult: ...
    def solve_batch(self, slips: Any, loads: Any, threads: int = 1,
                    sensitivities: Sensitivities = ...) -> Dict[str, Any]: ...

class WongReeceReece:
    sensitivity_parameters: ClassVar[Tuple[str, ...]]
    wheel: Wheel
    soil: ReeceSoil
    options: WongReeceOptions
    def __init__(self, wheel: Wheel, soil: ReeceSoil, options: WongReeceOptions = ...) -> None: ...
    def try_solve(self, slip: float, load: Optional[float] = None,
                  sensitivities: Sensitivities = ...) -> WongReeceResult: ...
    def solve(self, slip: float, load: Optional[float] = None,
              sensitivities: Sensitivities = ...) -> WongReeceResult: ...
    def solve_batch(self, slips: Any, loads: Any, threads: int = 1,
                    sensitivities: Sensitivities = ...) -> Dict[str, Any]: ...
