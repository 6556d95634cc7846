"""Type stubs of the extension module ``shellcrack._shellcrack`` (the core's classes).

Units are SI; the keys of the energy dicts name theirs (``_J`` joules, ``_s`` seconds,
``_rel`` relative). Arrays are copies of the core's state, made when asked for.
"""

import os
from typing import Any, Dict, List, Literal, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt

PathLike = Union[str, "os.PathLike[str]"]
SceneValue = Union[bool, int, float, str, None, tuple, list]

__version__: str
CORRECT_DEFINITION: str

class ShellcrackError(Exception):
    """A shellcrack error: ``kind`` says whose fault, ``exit_code`` what the command line exits with."""

    kind: str
    exit_code: int

class InputError(ShellcrackError):
    """Bad input: a scene, an override, an option, an input file (exit code 2)."""

class RunError(ShellcrackError):
    """A computation that could not be carried out, a run that blew up or failed (exit code 3).
    Raised by ``Scene.run``, it carries the ``Run`` as ``run``."""

    run: "Run"

class OtherError(ShellcrackError):
    """An output that cannot be written, a folder another run holds (exit code 1)."""

class Scene:
    """A scene, its overrides applied and validated."""

    @staticmethod
    def load(path: PathLike, set: Optional[Mapping[str, SceneValue]] = None) -> "Scene":
        """Reads a scene file; ``set`` as ``--set path=value`` (numbers, bools, tuples, or
        RON text as a str: ``{"crack.speed": "Fraction(0.3)"}``)."""
    @staticmethod
    def from_text(
        text: str, path: Optional[PathLike] = None, set: Optional[Mapping[str, SceneValue]] = None
    ) -> "Scene":
        """A scene from RON text; relative paths in it are relative to ``path``'s folder."""
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str:
        """The file it was read from, or the name given to its text."""
    @property
    def warnings(self) -> List[str]: ...
    @property
    def text(self) -> str:
        """The scene with its overrides applied, as RON (a run's ``scene.ron``)."""
    def run(
        self, out: Optional[PathLike] = None, progress: bool = True, force: bool = False, check: bool = True
    ) -> "Run":
        """Runs to the end as ``shellcrack run`` does (into ``out`` when given). Ctrl-C stops
        it at its next safe point and raises KeyboardInterrupt; with ``check``, a run that did
        not complete raises RunError."""
    def world(self) -> "World":
        """The scene built, as a World to step by hand."""

class Run:
    """A finished run's results."""

    @property
    def energies(self) -> Dict[str, npt.NDArray[Any]]:
        """The columns of ``energies.csv``: ``step`` (int64), ``time_s`` [s], the energies
        ``kinetic_translational_J`` … ``balance_J`` [J], ``balance_error_rel`` [-]; to the bit."""
    def energies_df(self) -> Any:
        """The energies as a pandas DataFrame indexed by step."""
    @property
    def platens(self) -> Dict[str, npt.NDArray[Any]]:
        """``platen<k>_advance_m`` [m] and ``platen<k>_force_N`` [N] per row (empty without platens)."""
    @property
    def summary(self) -> Dict[str, Any]:
        """The fields of ``summary.json``."""
    @property
    def fracture(self) -> Optional[Dict[str, Any]]:
        """The fracture analysis (``G_ID``, ``G_I0`` [J/m²], ``ratio``, … and ``curves``, the
        columns of ``fracture.csv``), or None."""
    @property
    def out(self) -> Optional[str]: ...
    @property
    def status(self) -> str:
        """``completed``, ``interrupted``, ``blown_up`` or ``failed``."""

class World:
    """A world stepped by hand through its scene's programme (the runner a run uses)."""

    def step(self, n: int = 1) -> int:
        """Advances ``n`` steps (fewer at the programme's end); returns the steps taken. The GIL
        is released; Ctrl-C stops it between chunks and raises KeyboardInterrupt."""
    @property
    def steps(self) -> int: ...
    @property
    def time(self) -> float:
        """Simulated time [s]."""
    @property
    def dt(self) -> float:
        """Time step [s]."""
    @property
    def finished(self) -> bool: ...
    @property
    def status(self) -> str: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """N×3 element centres [m]."""
    @property
    def displacements(self) -> npt.NDArray[np.float64]:
        """N×3 [m]."""
    @property
    def velocities(self) -> npt.NDArray[np.float64]:
        """N×3 [m/s]."""
    @property
    def rotations(self) -> npt.NDArray[np.float64]:
        """N×3 rotation vectors, axis × angle [rad]."""
    @property
    def angular_velocities(self) -> npt.NDArray[np.float64]:
        """N×3 [rad/s]."""
    @property
    def radii(self) -> npt.NDArray[np.float64]:
        """N [m]."""
    @property
    def beams(self) -> npt.NDArray[np.uint32]:
        """M×2 element indices."""
    @property
    def release_factor(self) -> npt.NDArray[np.float64]:
        """M release factors λ [-] (1 intact, 0 released)."""
    @property
    def axial_stress(self) -> npt.NDArray[np.float64]:
        """M signed axial stresses, tension positive [Pa]."""
    @property
    def crack_speed(self) -> Optional[float]:
        """The imposed crack's front speed [m/s], or None."""
    @property
    def crack_beams(self) -> npt.NDArray[np.uint32]:
        """The beams of the imposed crack's path."""
    def write_vtu(self, path: PathLike, format: Literal["binary", "compressed", "ascii"] = "binary") -> None:
        """Writes the state as a ``.vtu`` file, as a run's VTK series does."""
    def energies(self) -> Dict[str, float]:
        """The energies now, keyed as ``energies.csv``'s columns (without ``step``)."""
    @property
    def rows(self) -> Dict[str, npt.NDArray[Any]]:
        """The rows recorded so far, as ``Run.energies``."""
    def energies_df(self) -> Any: ...

def correct_csv(tests: PathLike, curves: List[PathLike]) -> str: ...
def report_series_csv(key: str, quick: bool = False, progress: bool = True) -> str: ...
def series_keys() -> List[str]:
    """The keys of ``report fracture``'s series, and ``waves``."""
