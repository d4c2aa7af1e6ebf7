"""plunge: a 2D incompressible SPH water-entry solver as an FMI 2.0 Co-Simulation FMU, from Python.

The package carries the FMU (`fmu_path()`) and couples it with a rigid cylinder:

- `Fluid`: one FMU instance (parameters, the body's kinematics in, forces out, `saved_state()`);
- `RigidBody`: the cylinder the master integrates;
- `ExplicitCoupling`, `AddedMassCoupling`, `ImplicitCoupling`: the coupling schemes, one `step()` each;
- `drop(...)`: a free fall into the basin; `forced_motion(...)`: a prescribed trajectory;
- `sweep(cases)`: a table of drops as Dask tasks (`grid(...)` builds the cases);
- `converge(scene, dx)`: a scene at several spacings and the discretisation error of what it reports
  (`plunge converge`, the command-line program).

`python -m plunge drop --density 500 --dx 0.01` runs a drop from the command line, `python -m plunge
sweep ...` a sweep (`python -m plunge --help`).
"""

from .converge import ConvergeError, converge
from .coupling import (
    SCHEMES,
    WATER_DENSITY,
    AddedMassCoupling,
    CouplingResult,
    CouplingScheme,
    ExplicitCoupling,
    FreeFallCase,
    ImplicitCoupling,
    StepResult,
    energy_drift,
    energy_reference,
    make_scheme,
    run_free_fall,
)
from .drop import contact_time, drop, drop_case, plot_drop
from .fluid import FMUError, Fluid, SavedState, fmu_path
from .forced_motion import ForcedMotionResult, forced_motion
from .monolithic import compare_penetration, monolithic_run
from .rigid_body import GRAVITY, BodyContact, RigidBody
from .sweep import SweepError, case_id, grid, sweep, validate_cases
from .tables import pyplot, read_csv, write_csv

__version__ = "0.1.0"

__all__ = [
    "SCHEMES", "WATER_DENSITY", "GRAVITY", "AddedMassCoupling", "BodyContact", "ConvergeError", "CouplingResult",
    "CouplingScheme", "converge",
    "ExplicitCoupling", "FMUError", "FreeFallCase", "Fluid", "ForcedMotionResult", "ImplicitCoupling", "RigidBody",
    "SavedState", "StepResult", "SweepError", "case_id", "compare_penetration", "contact_time", "drop", "drop_case",
    "energy_drift", "energy_reference", "fmu_path", "forced_motion", "grid", "make_scheme", "monolithic_run",
    "plot_drop", "pyplot", "read_csv", "run_free_fall", "sweep", "validate_cases", "write_csv",
]
