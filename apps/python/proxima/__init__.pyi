# Type stubs of the proxima package (the C++ classes of _proxima and the Python API).
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union
import os

import numpy as np
import numpy.typing as npt

PathLike = Union[str, os.PathLike]

class InputError(ValueError):
    """A malformed input file: file, line, column (1-based; 0: the whole file), byte_offset
    (ULog), rule."""
    file: str
    line: int
    column: int
    byte_offset: int
    rule: str

class OptionError(ValueError):
    """An option this input cannot meet: option (the field's name), rule."""
    option: str
    rule: str

class Log:
    """A flight log: named columns of equal length (v1 schema) and metadata."""
    def __init__(self, columns: Dict[str, npt.ArrayLike], metadata: Dict[str, str] = ...,
                 notes: List[str] = ..., path: str = ...) -> None: ...
    @property
    def columns(self) -> List[str]: ...
    @property
    def metadata(self) -> Dict[str, str]: ...
    @property
    def notes(self) -> List[str]: ...
    @property
    def path(self) -> str: ...
    def __len__(self) -> int: ...
    def __getitem__(self, column: str) -> npt.NDArray[np.float64]:
        """A column as a read-only view (KeyError if absent)."""
    def __contains__(self, column: str) -> bool: ...
    def to_numpy(self) -> npt.NDArray[np.float64]:
        """(rows, columns), a copy, in the order of `columns`."""
    def to_pandas(self) -> Any:
        """A pandas DataFrame (metadata in .attrs)."""
    def write_csv(self, path: str) -> None: ...

def read_log(path: str) -> Log:
    """Reads a v1 CSV or a PX4 ULog; InputError names the file, line and column."""

class EstimatorOptions:
    """Options of the MHE and the EKF (weights are inverse variances)."""
    def __init__(self, preset: str = "default", mass: float = 1.4) -> None: ...
    force_model: str
    accelerometer: bool
    force_time_constant: float
    window: int
    dt: float
    integrator: str
    integrator_steps: int
    measurement_weight: npt.NDArray[np.float64]
    process_weight: npt.NDArray[np.float64]
    arrival_weight: npt.NDArray[np.float64]
    state_lower: npt.NDArray[np.float64]
    state_upper: npt.NDArray[np.float64]
    arrival_update: str
    solver: str
    max_iterations: int
    loss: str
    loss_scale: float
    compute_covariance: bool
    max_gap: float
    @property
    def states(self) -> int: ...
    @property
    def measurements(self) -> int: ...

def estimator_presets() -> List[str]: ...
def estimator_options(preset: str = "default", mass: float = 1.4,
                      **fields: Any) -> EstimatorOptions: ...

class EstimateOptions:
    mass: Optional[float]
    vehicle: str
    config: str
    drag: Union[str, float, Tuple[float, float]]
    interval_input: str
    preset: str
    estimator: str
    mode: str
    rate: float
    iterations: int
    tune: bool
    force_model: str
    accelerometer: str
    max_position: float
    max_velocity: float
    max_thrust: float
    max_angle: float
    max_specific_force: float
    estimator_options: Optional[EstimatorOptions]
    tune_only: bool
    parallel_tuning: bool
    def validate(self) -> None:
        """ValueError naming the option and the rule broken."""

def estimate_options(**options: Any) -> EstimateOptions: ...

class Tuning:
    status: str
    usable: bool
    force_model: str
    levels: Dict[str, float]
    on_bound: Dict[str, int]
    log_likelihood: float
    initial_log_likelihood: float
    samples_used: int
    evaluations: int
    messages: List[str]
    notes: List[str]
    correlation: npt.NDArray[np.float64]
    options: EstimatorOptions
    specific_force_noise: float
    drag: Tuple[float, float]
    drag_sigma: Tuple[float, float]

class EstimateSummary:
    steps: int
    rates: Dict[str, float]
    multi_rate: bool
    accelerometer: bool
    thrust_unreliable: int
    skipped: List[str]
    resets: int
    solver_failures: int
    iteration_limits: int
    windows: int
    on_bound: int
    solve_time: Dict[str, float]
    has_truth: bool
    rms_error: Optional[Tuple[float, float, float]]

class Estimate:
    table: Optional[Log]
    tuning: Optional[Tuning]
    summary: Optional[EstimateSummary]
    estimator_options: EstimatorOptions
    preset_options: EstimatorOptions
    guard: List[str]
    drag: Tuple[float, float]
    drag_origin: str
    path: str
    mass: float
    mass_origin: str
    notes: List[str]
    rows: int
    wall_time: float
    def full_report(self) -> str: ...
    def brief_report(self) -> str: ...

class EstimateFailure:
    path: str
    error: BaseException

def estimate(log: Union[PathLike, Log], *, mass: Optional[float] = ..., vehicle: str = ...,
             config: str = ...,
             drag: Union[str, float, Tuple[float, float]] = ..., interval_input: str = ...,
             preset: str = ..., estimator: str = ...,
             mode: str = ..., rate: float = ..., iterations: int = ..., tune: bool = ...,
             force_model: str = ..., accelerometer: str = ..., max_position: float = ...,
             max_velocity: float = ..., max_thrust: float = ..., max_angle: float = ...,
             max_specific_force: float = ...,
             estimator_options: Optional[EstimatorOptions] = ...) -> Estimate:
    """Estimates the external force over a log, as `proxima estimate` does."""

def tune(log: Union[PathLike, Log], **options: Any) -> Estimate:
    """Fits the noise model to a log (estimate's options), without estimating."""

def summary_table(results: Iterable[Union[Estimate, EstimateFailure]]) -> Any:
    """One pandas DataFrame row per result."""

class EstimatorUpdate:
    status: str
    message: str
    time: float
    state: npt.NDArray[np.float64]
    force: npt.NDArray[np.float64]
    input: npt.NDArray[np.float64]
    covariance: npt.NDArray[np.float64]
    on_bound: bool
    iterations: int
    window_size: int
    solve_time: float

class _ForceEstimator:
    def __init__(self, mass: float, options: EstimatorOptions,
                 drag_horizontal: float = 0.0, drag_vertical: float = 0.0) -> None: ...
    def update(self, time: float, position: npt.ArrayLike, velocity: npt.ArrayLike,
               thrust: float, attitude: npt.ArrayLike,
               specific_force: Optional[npt.ArrayLike] = None, has_position: bool = True,
               has_velocity: bool = True, thrust_reliable: bool = True) -> EstimatorUpdate: ...
    def reset(self) -> None: ...
    @property
    def options(self) -> EstimatorOptions: ...

class MovingHorizonEstimator(_ForceEstimator): ...
class EkfForceObserver(_ForceEstimator): ...

class QpOptions:
    def __init__(self) -> None: ...
    max_iterations: int
    tolerance: float
    polish: bool
    warm_start: bool
    active_set_budget: int

class CeilingKnowledge:
    def __init__(self, height: float, alpha: float = 1.0, ceiling_model: str = "momentum",
                 rotor_radius: float = 0.12, arm_length: float = 0.225) -> None: ...
    height: float
    alpha: float
    ceiling_model: str
    rotor_radius: float
    arm_length: float

def ceiling_thrust_gain(ceiling: CeilingKnowledge, z: float, roll: float = 0.0,
                        pitch: float = 0.0) -> float: ...

class NmpcOptions:
    def __init__(self) -> None: ...
    @staticmethod
    def paper() -> NmpcOptions: ...
    horizon: int
    dt: float
    integrator_steps: int
    state_weight: npt.NDArray[np.float64]
    terminal_weight: npt.NDArray[np.float64]
    input_weight: npt.NDArray[np.float64]
    input_weight_order: str
    min_thrust: float
    max_thrust: float
    max_tilt: float
    max_yaw_error: float
    nominal_input: str
    state_lower: npt.NDArray[np.float64]
    state_upper: npt.NDArray[np.float64]
    state_bound_l1: float
    state_bound_l2: float
    max_sqp_iterations: int
    sqp_tolerance: float
    qp: QpOptions

def nmpc_options(paper: bool = False, **fields: Any) -> NmpcOptions: ...

class NmpcStep:
    status: str
    qp_status: str
    input: npt.NDArray[np.float64]
    fallback_used: bool
    constraints_active: bool
    sqp_iterations: int
    qp_iterations: int
    step_norm: float

class NonlinearMpc:
    def __init__(self, options: NmpcOptions, mass: float, drag_horizontal: float = 0.0,
                 drag_vertical: float = 0.0) -> None: ...
    def set_setpoint(self, state: npt.ArrayLike, yaw: float = 0.0) -> None: ...
    def set_reference(self, k: int, state: npt.ArrayLike, yaw: float) -> None: ...
    def set_force(self, force: npt.ArrayLike) -> None: ...
    def preparation(self) -> None: ...
    def feedback(self, x: npt.ArrayLike) -> NmpcStep: ...
    def set_ceiling(self, ceiling: Optional[CeilingKnowledge]) -> None: ...
    @property
    def has_ceiling(self) -> bool: ...
    def reset(self) -> None: ...
    def predicted_state(self, k: int) -> npt.NDArray[np.float64]: ...
    def planned_input(self, k: int) -> npt.NDArray[np.float64]: ...
    @property
    def horizon(self) -> int: ...
    @property
    def options(self) -> NmpcOptions: ...

class FlightOptions:
    """A simulated flight's options (see simulate for the names)."""
    controller: str
    estimator: str
    ceiling_distance: float
    seed: int
    duration: float
    switch_time: float
    start_distance: float
    hover_time: float
    climb_time: float
    settle_time: float
    ceiling_model: str
    alpha: float
    ceiling_height: float
    ground_effect: bool
    vehicle: str
    mass: Optional[float]
    mocap_rate: float
    mocap_noise: float
    mocap_latency: float
    mocap_drop: float
    mocap_outliers: float
    plant_rate: float
    controller_rate: float
    nominal_input: str
    sqp_iterations: int
    nmpc_clearance: Optional[float]
    nmpc_force: str
    nmpc_alpha: float
    delay_compensation: bool
    estimator_options: Optional[EstimatorOptions]
    force_step: npt.NDArray[np.float64]
    force_step_time: float
    force_sine: npt.NDArray[np.float64]
    force_sine_frequency: float
    log_throttle: bool

def flight_options(**options: Any) -> FlightOptions: ...

class Flight:
    log: Log
    summary: Dict[str, Any]

def simulate(**options: Any) -> Flight:
    """One closed-loop flight under a ceiling, as `proxima simulate` flies it."""

class Calibration:
    status: str
    message: str
    usable: bool
    values: Dict[str, float]
    sigmas: Dict[str, float]
    fitted: List[str]
    correlation: npt.NDArray[np.float64]
    reduced_chi_square: float
    rms_position_error: float
    rms_velocity_error: float
    at_bounds: List[str]
    notes: List[str]
    vehicle: Dict[str, float]

def calibrate(logs: Union[PathLike, Sequence[PathLike]],
              fit: Sequence[str] = ("max_thrust", "thrust_curve"),
              mass: Optional[float] = None, vehicle: str = "",
              fixed: Optional[Dict[str, float]] = None,
              priors: Optional[Dict[str, Tuple[float, float]]] = None,
              bounds: Optional[Dict[str, Tuple[float, float]]] = None,
              payloads: Sequence[float] = (), objective: str = "output-error",
              algorithm: str = "slsqp", global_start: bool = False,
              hover_shortcut: bool = False, output: str = "") -> Calibration:
    """Fits mass and thrust parameters to logged flights, as `proxima calibrate` does."""
