"""Type stubs of the compiled extension eacik._eacik (re-exported by the eacik package)."""

import enum
import os
from typing import Dict, List, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
"""Any real array: float64 arrays (strided views too) are read in place; float32, integer arrays
and sequences are converted to float64. Other dtypes raise TypeError."""
Pose = Union[ArrayLike, Tuple[ArrayLike, ArrayLike], "PoseReference"]
"""A 4x4 homogeneous matrix, a (position (3,), rotation (3, 3)) pair or a PoseReference."""
Twist = Union[ArrayLike, Tuple[ArrayLike, ArrayLike], None]
"""A (6,) [linear; angular] array, a (linear (3,), angular (3,)) pair, or None (zero)."""
F64 = npt.NDArray[np.float64]

LEFT: int
RIGHT: int
MAX_PLACEMENT: float

class ModelError(ValueError):
    """A URDF or topology that cannot be used; the message names the culprit."""

class ParameterError(ValueError):
    """A bad parameter or joint vector ("SolverParams::task.gamma = -1: must be positive and finite")."""

class Integrator(enum.IntEnum):
    Euler = 0
    AdamsBashforthMoulton = 1

class ReducedInverse(enum.IntEnum):
    MinimumNorm = 0
    TaskWeighted = 1

class Activation(enum.IntEnum):
    Linear = 0
    PowerSigmoid = 1

class DampingMode(enum.IntEnum):
    Constant = 0
    Adaptive = 1

class Method(enum.IntEnum):
    EacIk = 0
    Znn = 1
    Dls = 2

class Orientation(enum.IntEnum):
    RotationVector = 0
    EulerZYX = 1

class JointType(enum.IntEnum):
    Revolute = 0
    Continuous = 1
    Prismatic = 2
    Floating = 3
    Planar = 4

class StepStatus(enum.IntEnum):
    Ok = 0
    Limited = 1
    Degraded = 2
    RejectedInput = 3

class InputFault(enum.IntEnum):
    None_ = 0
    OutputSize = 1
    TorsoSize = 2
    TorsoPosition = 3
    TorsoVelocity = 4
    LeftPosition = 5
    LeftRotation = 6
    LeftLinearVelocity = 7
    LeftAngularVelocity = 8
    RightPosition = 9
    RightRotation = 10
    RightLinearVelocity = 11
    RightAngularVelocity = 12
    Secondary = 13
    ErrorOverflow = 14

@overload
def to_string(status: StepStatus) -> str:
    """The status's name ('ok', 'limited', 'degraded', 'rejected_input')."""
@overload
def to_string(fault: InputFault) -> str:
    """What the fault says, naming the field."""
@overload
def to_string(type: JointType) -> str:
    """The joint type's name ('revolute', ...)."""

class TaskParams:
    position_weight: float
    orientation_weight: float
    gamma: float
    gain: float
    def __init__(self) -> None: ...

class SecondaryParams:
    feedforward: bool
    arm_damping: float
    posture_gain: float
    limit_avoidance_gain: float
    def __init__(self) -> None: ...

class EacParams:
    inverse: ReducedInverse
    singular_threshold: float
    max_damping: float
    def __init__(self) -> None: ...

class ZnnParams:
    activation: Activation
    power_sigmoid_exponent: float
    power_sigmoid_slope: float
    block_diagonal: bool
    def __init__(self) -> None: ...

class DlsParams:
    mode: DampingMode
    damping: float
    singular_threshold: float
    block_diagonal: bool
    def __init__(self) -> None: ...

class LimitParams:
    max_joint_speed: float
    saturate_in_solve: bool
    def __init__(self) -> None: ...

class RecoveryParams:
    enabled: bool
    stall_time: float
    stall_error: float
    progress: float
    retreat_gain: float
    retreat_tolerance: float
    retreat_time: float
    keep_relative: bool
    def __init__(self) -> None: ...

class IntegrationParams:
    scheme: Integrator
    substeps: int
    max_substeps: int
    substep_error: float
    substep_singular: float
    substep_singular_step: float
    substep_singular_floor: float
    substep_stall_error: float
    matched_decay: bool
    def __init__(self) -> None: ...

class ShaperParams:
    damping: float
    frequency: float
    def __init__(self) -> None: ...

class SolverParams:
    """Every tunable by stage, as in C++; SolverParams() is the recommended configuration."""
    dt: float
    degraded_error: float
    input_limit: float
    task: TaskParams
    secondary: SecondaryParams
    eac: EacParams
    znn: ZnnParams
    dls: DlsParams
    limits: LimitParams
    recovery: RecoveryParams
    integration: IntegrationParams
    shaper: ShaperParams
    @overload
    def __init__(self) -> None: ...
    @overload
    def __init__(self, other: SolverParams) -> None: ...
    @staticmethod
    def recommended() -> SolverParams: ...
    @staticmethod
    def paper() -> SolverParams: ...
    def copy(self) -> SolverParams: ...
    def validate(self) -> None: ...
    def validate_all(self) -> None: ...

class Mimic:
    joint: str
    multiplier: float
    offset: float

class Joint:
    name: str
    type: JointType
    parent: int
    parent_link: str
    child_link: str
    axis: F64
    lower: float
    upper: float
    velocity_limit: float
    mimic: Optional[Mimic]

class Model:
    name: str
    root_link: str
    joints: List[Joint]
    num_joints: int
    joint_names: List[str]
    link_names: List[str]
    def find_joint(self, name: str) -> int: ...
    def find_link(self, name: str) -> int: ...
    def is_fixed_joint(self, name: str) -> bool: ...
    def joint(self, name: str) -> Joint: ...
    def link_pose(self, link: str, q: ArrayLike) -> Tuple[F64, F64]: ...

def load_urdf(path: Union[str, os.PathLike]) -> Model:
    """Parse a URDF file; raises ModelError naming the file and the culprit."""
def load_urdf_string(text: str) -> Model:
    """Parse a URDF document held in a string; raises ModelError naming the culprit."""

class ChainMimic:
    joint: int
    source: int
    multiplier: float
    offset: float

class JointBounds:
    lower: float
    upper: float
    velocity: float

class DualArmTopology:
    base_link: str
    tip_links: List[str]
    split_link: str
    torso: List[int]
    arms: List[List[int]]
    locked: Dict[int, float]
    mimics: List[ChainMimic]
    nb: int
    def na(self, arm: int) -> int: ...
    def torso_names(self, model: Model) -> List[str]: ...
    def arm_names(self, model: Model, arm: int) -> List[str]: ...
    def bounds(self, model: Model, joint: int) -> JointBounds: ...

def make_dual_arm_topology(model: Model, base_link: str, left_tip: str, right_tip: str,
                           torso_joints: Optional[Sequence[str]] = None,
                           locked_joints: Optional[Dict[str, float]] = None) -> DualArmTopology:
    """The dual-arm topology; raises ModelError naming the culprit."""

class Tip:
    position: F64  # (3,) [m], read-only
    rotation: F64  # (3, 3), read-only
    jacobian: F64  # (6, nb + na), read-only
    def matrix(self) -> F64: ...

class Kinematics:
    nb: int
    topology: DualArmTopology
    torso_lower: F64
    torso_upper: F64
    torso_velocity_limit: F64
    torso_names: List[str]
    def __init__(self, model: Model, topology: DualArmTopology) -> None: ...
    def na(self, arm: int) -> int: ...
    def compute(self, qb: ArrayLike, q_left: ArrayLike, q_right: ArrayLike) -> Tuple[Tip, Tip]: ...
    def forward(self, qb: ArrayLike, q_left: ArrayLike, q_right: ArrayLike) -> Tuple[Tip, Tip]: ...
    def arm_lower(self, arm: int) -> F64: ...
    def arm_upper(self, arm: int) -> F64: ...
    def arm_velocity_limit(self, arm: int) -> F64: ...
    def arm_names(self, arm: int) -> List[str]: ...

class StepFlags:
    velocity_limited: bool
    position_limited: bool
    task_scaled: bool
    damped: bool
    orientation_singular: bool
    numerical_failure: bool
    bad_input: bool
    retreating: bool

class Diagnostics:
    e1: F64
    e2: F64
    e12: F64
    eps: F64
    lambda_: F64
    cost: F64
    min_eigenvalue: float
    damping: float
    substeps: int
    saturated: int
    task_scale: float
    flags: StepFlags
    input_fault: InputFault

class PoseReference:
    position: F64
    rotation: F64
    linear_velocity: F64
    angular_velocity: F64
    def __init__(self, position: Optional[ArrayLike] = None, rotation: Optional[ArrayLike] = None,
                 linear_velocity: Optional[ArrayLike] = None, angular_velocity: Optional[ArrayLike] = None) -> None: ...
    @staticmethod
    def from_matrix(pose: ArrayLike, twist: Twist = None) -> PoseReference: ...
    def matrix(self) -> F64: ...

class Input:
    torso_position: F64
    torso_velocity: F64
    secondary: F64
    left: PoseReference
    right: PoseReference
    use_secondary: bool

class Output:
    command_position: F64
    command_velocity: F64
    ik_position: F64
    ik_velocity: F64
    status: StepStatus
    diagnostics: Diagnostics
    input_fault: InputFault

class RunResult:
    command_position: F64
    command_velocity: F64
    ik_position: F64
    ik_velocity: F64
    e1: F64
    e2: F64
    e12: F64
    eps: F64
    lambda_: F64
    cost: F64
    min_eigenvalue: F64
    damping: F64
    task_scale: F64
    substeps: npt.NDArray[np.int32]
    saturated: npt.NDArray[np.int32]
    status: npt.NDArray[np.uint8]
    input_fault: npt.NDArray[np.uint8]

class StaticSolveOptions:
    tolerance: float
    max_iterations: int
    damping: float
    max_step: float
    def __init__(self, tolerance: float = 1e-10, max_iterations: int = 500, damping: float = 1e-4,
                 max_step: float = 0.2) -> None: ...

class StaticSolveResult:
    converged: bool
    iterations: int
    error: List[float]
    message: str
    q_left: F64
    q_right: F64
    def __bool__(self) -> bool: ...

def solve_static(kinematics: Kinematics, params: SolverParams, torso_position: ArrayLike, left: Pose, right: Pose,
                 q_left: ArrayLike, q_right: ArrayLike,
                 options: Optional[StaticSolveOptions] = None) -> StaticSolveResult: ...

class Solver:
    """The interface of EacIk, ZnnIk, DlsIk. Not thread-safe: one solver per thread."""
    kinematics: Kinematics
    params: SolverParams
    position: F64
    lower_limit: F64
    upper_limit: F64
    speed_limit: F64
    num_joints: int
    nb: int
    method: str
    joint_names: List[str]
    torso_names: List[str]
    @overload
    def step(self, input: Input, output: Output) -> StepStatus: ...
    @overload
    def step(self, torso_position: ArrayLike, torso_velocity: ArrayLike, left: Pose, right: Pose,
             left_twist: Twist = None, right_twist: Twist = None, secondary: Optional[ArrayLike] = None,
             out: Optional[Output] = None) -> Output: ...
    def run(self, torso_position: ArrayLike, torso_velocity: ArrayLike, left_position: ArrayLike,
            left_rotation: ArrayLike, right_position: ArrayLike, right_rotation: ArrayLike,
            left_linear_velocity: Optional[ArrayLike] = None, left_angular_velocity: Optional[ArrayLike] = None,
            right_linear_velocity: Optional[ArrayLike] = None,
            right_angular_velocity: Optional[ArrayLike] = None,
            out: Optional[RunResult] = None) -> RunResult: ...
    def reset(self, q_left: ArrayLike, q_right: ArrayLike) -> None: ...
    def set_posture(self, posture: ArrayLike) -> None: ...
    def solve_static(self, torso_position: ArrayLike, left: Pose, right: Pose, q_left: ArrayLike,
                     q_right: ArrayLike, options: Optional[StaticSolveOptions] = None) -> StaticSolveResult: ...
    def make_input(self) -> Input: ...
    def make_output(self) -> Output: ...

class EacIk(Solver):
    def __init__(self, model: Model, topology: DualArmTopology, params: Optional[SolverParams] = None,
                 orientation: Orientation = ...) -> None: ...

class ZnnIk(Solver):
    def __init__(self, model: Model, topology: DualArmTopology, params: Optional[SolverParams] = None,
                 orientation: Orientation = ...) -> None: ...

class DlsIk(Solver):
    def __init__(self, model: Model, topology: DualArmTopology, params: Optional[SolverParams] = None,
                 orientation: Orientation = ...) -> None: ...

class SyncIk(Solver):
    def __init__(self, model: Model, topology: DualArmTopology, params: Optional[SolverParams] = None,
                 orientation: Orientation = ...) -> None: ...

def make_solver(method: Union[Method, str], model: Model, topology: DualArmTopology,
                params: Optional[SolverParams] = None, orientation: Orientation = ...) -> Solver: ...

class paper:
    """The paper's Section 4 path and posture (a submodule)."""
    @staticmethod
    def comfort_posture() -> F64: ...
    @staticmethod
    def torso(t: float) -> Tuple[F64, F64]: ...
    @staticmethod
    def section4(arm: int, t: float) -> PoseReference: ...
    @staticmethod
    def section4_path(t: ArrayLike) -> Dict[str, F64]: ...
