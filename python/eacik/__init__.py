"""eacik: real-time bimanual inverse kinematics (EAC-IK, ZNN, DLS) for humanoid upper bodies.

The compiled extension ``eacik._eacik`` holds the model, the topology, the kinematics and the
solvers with run-time sizes; everything is re-exported here. See docs/python.md.
"""

from . import _eacik
from ._eacik import (
    LEFT,
    MAX_PLACEMENT,
    RIGHT,
    Activation,
    ChainMimic,
    DampingMode,
    DlsIk,
    DlsParams,
    DualArmTopology,
    EacIk,
    EacParams,
    Diagnostics,
    Input,
    InputFault,
    IntegrationParams,
    Integrator,
    Joint,
    JointBounds,
    JointType,
    Kinematics,
    LimitParams,
    RecoveryParams,
    Method,
    Mimic,
    Model,
    ModelError,
    Orientation,
    Output,
    ParameterError,
    PoseReference,
    ReducedInverse,
    RunResult,
    SecondaryParams,
    ShaperParams,
    Solver,
    SolverParams,
    StaticSolveOptions,
    StaticSolveResult,
    StepFlags,
    StepStatus,
    TaskParams,
    Tip,
    ZnnIk,
    ZnnParams,
    load_urdf,
    load_urdf_string,
    make_dual_arm_topology,
    make_solver,
    paper,
    solve_static,
    to_string,
)

__all__ = [name for name in dir(_eacik) if not name.startswith("_")]
__version__ = "0.1.0"
