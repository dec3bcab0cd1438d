"""Type stubs of the native module ``pitsil._pitsil`` (use the ``pitsil`` package instead).

Every function takes C-contiguous float64 (N, 3) arrays checked by ``pitsil``.
"""

from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

DEFAULT_VIEW_DISTANCE: float

#: The keyword arguments of a reduction as ``pitsil`` checks them:
#: ``(gamma_v, pit_e, tones, sil_e, sil_tones, seed, range)`` (``gamma_v`` None for automatic).
ReduceArgs = Tuple[Optional[float], List[float], List[float], List[float], List[float], int, bool]

def hpr(
    points: npt.NDArray[np.float64],
    viewpoint: Tuple[float, float, float],
    gamma: Optional[float] = None,
    radius: Optional[float] = None,
) -> npt.NDArray[np.uint32]:
    """Visible indices (see ``pitsil.hpr``)."""

def tpo(
    points: npt.NDArray[np.float64], target: Tuple[float, float, float], gamma: float
) -> npt.NDArray[np.uint32]:
    """Occluder indices (see ``pitsil.tpo``)."""

def auto_gamma(points: npt.NDArray[np.float64], viewpoint: Tuple[float, float, float]) -> float:
    """The automatic γv (see ``pitsil.auto_gamma``)."""

def hull(
    points: npt.NDArray[np.float64], triangles: bool
) -> Tuple[npt.NDArray[np.uint32], Optional[npt.NDArray[np.uint32]]]:
    """Hull vertices and, when asked for, triangles (see ``pitsil.hull``)."""

class Cancelled(Exception):
    """A reduction stopped by its token (see ``pitsil.Cancelled``)."""

class CancelToken:
    """A flag that stops reductions (see ``pitsil.CancelToken``)."""

    def __init__(self) -> None: ...
    def cancel(self) -> None: ...
    def is_cancelled(self) -> bool: ...

class Reducer:
    """A cloud held for reductions from successive viewpoints (see ``pitsil.Reducer``)."""

    def __init__(self, points: npt.NDArray[np.float64]) -> None: ...
    def __len__(self) -> int: ...
    def points(self) -> npt.NDArray[np.float64]: ...
    def reduce(
        self,
        viewpoint: Tuple[float, float, float],
        options: ReduceArgs,
        cancel: Optional[CancelToken],
    ) -> Dict[str, Any]:
        """The reduction's fields as a dict (see ``pitsil.Reducer.reduce``)."""
    def preview(
        self,
        viewpoint: Tuple[float, float, float],
        factor: int,
        options: ReduceArgs,
        cancel: Optional[CancelToken],
    ) -> Dict[str, Any]:
        """The preview's fields as a dict (see ``pitsil.Reducer.preview``)."""

def view_point(
    positions: npt.NDArray[np.float64], azimuth: float, elevation: float, distance: float, up: str
) -> Tuple[float, float, float]:
    """The viewpoint of a view around the bounding box (see ``pitsil.view_point``)."""

def read(path: str) -> Dict[str, Any]:
    """The fields of a ``pitsil.Cloud`` as a dict (see ``pitsil.read``)."""

def write(
    path: str,
    points: npt.NDArray[np.float64],
    names: List[str],
    columns: List[npt.NDArray[np.float64]],
    ascii: bool = False,
) -> None:
    """Writes points and attribute columns (see ``pitsil.write``)."""
