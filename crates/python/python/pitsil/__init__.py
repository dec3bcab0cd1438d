"""pitsil: make dense 3D point clouds readable from a viewpoint.

Exact hidden point removal (HPR), target point occlusion (TPO), the exact 3D convex hull and the
Katz & Tal (CVPR 2013) reduction to pits and silhouettes, on numpy arrays. The work is done by
the Rust crates ``pitsil-core`` and ``pitsil-io`` (the same code as the ``pitsil`` command-line
tool, so the same points, viewpoint and seed give exactly the CLI's result); the GIL is released
while it runs.

Points are any (N, 3) array-like of numbers (float64 or float32, C or Fortran order, a list of
lists; integers are converted). Indices come back as ascending ``numpy.uint32`` arrays.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _pitsil

__all__ = [
    "CancelToken",
    "Cancelled",
    "Cloud",
    "Preview",
    "Reducer",
    "Reduction",
    "Scan",
    "auto_gamma",
    "hpr",
    "hull",
    "preview",
    "read",
    "reduce",
    "tpo",
    "view_point",
    "write",
    "DEFAULT_VIEW_DISTANCE",
]

#: Default distance of :func:`view_point`, in bounding-box diagonals (``pitsil reduce --view``).
DEFAULT_VIEW_DISTANCE: float = _pitsil.DEFAULT_VIEW_DISTANCE

PathLike = Union[str, "os.PathLike[str]"]


def _as_array(points: Any, *, allow_nonfinite: bool = False, what: str = "points") -> np.ndarray:
    """``points`` as a C-contiguous float64 (N, 3) array, or a clear exception.

    TypeError for data that are not numbers, ValueError for a wrong shape, an empty array or
    (unless ``allow_nonfinite``) a NaN or infinite coordinate, naming the first bad row.
    """
    try:
        a = np.asarray(points)
    except ValueError as e:  # ragged nested sequences
        raise ValueError(f"{what} must be an (N, 3) array of numbers: {e}") from None
    if a.dtype.kind == "O":
        try:
            a = a.astype(np.float64)
        except (TypeError, ValueError):
            raise TypeError(f"{what} must hold numbers, got Python objects that are not") from None
    if a.dtype.kind not in "iuf":
        raise TypeError(f"{what} must hold numbers (integers or floats), got dtype {a.dtype}")
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{what} must have shape (N, 3), got {a.shape}")
    if a.shape[0] == 0:
        raise ValueError(f"{what} is empty: no points")
    a = np.ascontiguousarray(a, dtype=np.float64)
    if not allow_nonfinite:
        finite = np.isfinite(a).all(axis=1)
        if not finite.all():
            row = int(np.argmin(finite))
            raise ValueError(
                f"{what}: row {row} has a non-finite coordinate {a[row].tolist()} "
                "(drop rows with NaN or inf first)"
            )
    return a


def _as_point(p: Any, what: str) -> Tuple[float, float, float]:
    """A finite 3D point from any sequence of three numbers."""
    try:
        a = np.asarray(p, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise TypeError(f"{what} must be three numbers, got {p!r}") from None
    if a.shape != (3,):
        raise ValueError(f"{what} must be three numbers X, Y, Z, got {p!r}")
    if not np.isfinite(a).all():
        raise ValueError(f"{what} must be three finite numbers, got {a.tolist()}")
    return (float(a[0]), float(a[1]), float(a[2]))


def _as_number(v: Any, what: str) -> float:
    """A Python float from a real number (TypeError for anything else)."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"{what} must be a number, got {v!r}")
    return float(v)


def _as_numbers(v: Any, what: str) -> List[float]:
    """A list of floats from a sequence of real numbers."""
    if isinstance(v, (str, bytes)):
        raise TypeError(f"{what} must be a sequence of numbers, got {v!r}")
    try:
        items = list(v)
    except TypeError:
        raise TypeError(f"{what} must be a sequence of numbers, got {v!r}") from None
    return [_as_number(x, what) for x in items]


def hpr(
    points: Any,
    viewpoint: Sequence[float],
    *,
    gamma: Optional[float] = None,
    radius: Optional[float] = None,
) -> np.ndarray:
    """Indices of the points visible from ``viewpoint`` (hidden point removal).

    Args:
        points: (N, 3) array-like of numbers.
        viewpoint: the eye, three numbers.
        gamma: exponent of the inversion, a number < 0 (Katz & Tal 2013, Eq. 1). ``None`` (with
            no ``radius``) uses the automatic γv derived from the angular density of the front
            surface, as ``pitsil visible`` does without ``--gamma``: the visible set
            :func:`reduce` takes (on a noisy cloud, γv varied over the directions so that the
            far sides of thin parts do not leak through, see :func:`auto_gamma`).
        radius: use Katz 2007 spherical flipping with this radius instead, with Open3D's
            meaning of R (``PointCloud.hidden_point_removal(camera, radius)``).

    Returns:
        Ascending ``uint32`` indices of the visible points. The hull is exact, so this is every
        point Open3D returns for the same radius plus the extreme points qhull drops.

    Raises:
        ValueError: bad shape, empty or non-finite points, a bad parameter, both ``gamma`` and
            ``radius``, or a degenerate cloud (fewer than 4 distinct points, all coplanar).
        TypeError: points or parameters that are not numbers.

    Example:
        >>> import numpy as np, pitsil
        >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
        >>> pitsil.hpr(cube, [0.5, 0.5, 5.0]).tolist()  # the face towards the eye
        [1, 3, 5, 7]
        >>> len(pitsil.hpr(cube, [0.5, 0.5, 5.0], radius=100.0))  # Open3D's spherical flipping
        8
    """
    a = _as_array(points)
    vp = _as_point(viewpoint, "viewpoint")
    g = None if gamma is None else _as_number(gamma, "gamma")
    r = None if radius is None else _as_number(radius, "radius")
    return _pitsil.hpr(a, vp, g, r)


def tpo(points: Any, target: Sequence[float], gamma: float) -> np.ndarray:
    """Indices of the points that occlude ``target`` from observers at infinity (TPO).

    Args:
        points: (N, 3) array-like of numbers.
        target: the target point, three numbers.
        gamma: the TPO exponent, 0 < gamma < 1 (Katz & Tal 2013, Eq. 3).

    Returns:
        Ascending ``uint32`` indices (``pitsil occluding``).

    Raises:
        ValueError: bad points, gamma outside (0, 1), or a degenerate cloud.
        TypeError: points or parameters that are not numbers.

    Example:
        >>> import numpy as np, pitsil
        >>> shell = np.vstack([np.eye(3), -np.eye(3)])  # six points around the origin
        >>> pitsil.tpo(shell, [0, 0, 0], 0.5).tolist()
        [0, 1, 2, 3, 4, 5]
    """
    a = _as_array(points)
    t = _as_point(target, "target")
    return _pitsil.tpo(a, t, _as_number(gamma, "gamma"))


def auto_gamma(points: Any, viewpoint: Sequence[float]) -> float:
    """The automatic γv for ``points`` seen from ``viewpoint``.

    This is ``−3.2·δ^(5/3)·D^(−1/2)`` for the angular spacing δ of the front surface and the
    log-depth range D of the cloud (D clamped to [0.05, 1], the result to [−0.1, −1e−6]),
    divided by up to 1.4 when the cloud's residual at its spacing is noise
    (``pitsil_core::gamma``, "Noise: γv and its field"): the value :func:`hpr` and
    :func:`reduce` use by default. On a noisy cloud their visible set withdraws that division
    in the directions where thin parts lie close behind the front, so that their far sides do
    not leak through.

    Example:
        >>> import numpy as np, pitsil
        >>> i = np.arange(2000); t = i * 2.399963; z = 1 - 2 * (i + 0.5) / 2000
        >>> sphere = np.stack([np.sqrt(1 - z * z) * np.cos(t), np.sqrt(1 - z * z) * np.sin(t), z], 1)
        >>> g = pitsil.auto_gamma(sphere, [0, 0, 5])
        >>> -1e-1 <= g <= -1e-6
        True
        >>> g == pitsil.auto_gamma(sphere[::-1], [0, 0, 5])  # the order of the points does not matter
        True
    """
    return _pitsil.auto_gamma(_as_array(points), _as_point(viewpoint, "viewpoint"))


def hull(points: Any, *, triangles: bool = False) -> Union[np.ndarray, Tuple[np.ndarray, np.ndarray]]:
    """The exact convex hull of ``points``.

    Args:
        points: (N, 3) array-like of numbers.
        triangles: also return the hull's triangles.

    Returns:
        Ascending ``uint32`` indices of the extreme points (exact duplicates of an extreme point
        included), as ``pitsil hull --indices``; with ``triangles=True`` a pair
        ``(vertices, triangles)`` where ``triangles`` is an (M, 3) ``uint32`` array of point
        indices, outward oriented (counter-clockwise seen from outside).

    Raises:
        ValueError: bad points, fewer than 4 distinct points, collinear or coplanar points.
        TypeError: points that are not numbers.

    Example:
        >>> import numpy as np, pitsil
        >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
        >>> centre = np.vstack([cube, [[0.5, 0.5, 0.5]]])
        >>> pitsil.hull(centre).tolist()  # the centre, index 8, is not a vertex
        [0, 1, 2, 3, 4, 5, 6, 7]
        >>> vertices, triangles = pitsil.hull(centre, triangles=True)
        >>> triangles.shape
        (12, 3)
    """
    v, t = _pitsil.hull(_as_array(points), bool(triangles))
    return (v, t) if triangles else v


@dataclass(frozen=True)
class Reduction:
    """The result of :func:`reduce`, one entry per input point where it is an array.

    Attributes:
        selected: ascending ``uint32`` indices of the kept points (``pitsil reduce --indices``).
        visible: ``bool`` per point: in the visible set V (all true in range mode).
        pit_level: ``uint8`` per point: smallest pit level (1-based) holding the point, 0 = none
            (the ``pit_level`` column of ``--labels``).
        sil_level: ``uint8`` per point: smallest silhouette level holding the point, 0 = none.
        gamma_v: the γv used (the automatic value when ``gamma_v="auto"``).
        pit_counts: size of each pit level's set (before tones).
        sil_counts: size of each silhouette level's set (before tones).

    Example:
        >>> import numpy as np, pitsil
        >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
        >>> r = pitsil.reduce(cube, [0.5, 0.5, 5.0], range=True)
        >>> bool(r.visible.all()), r.pit_level.shape, len(r.pit_counts)
        (True, (8,), 3)
    """

    selected: np.ndarray
    visible: np.ndarray
    pit_level: np.ndarray
    sil_level: np.ndarray
    gamma_v: float
    pit_counts: Tuple[int, ...] = ()
    sil_counts: Tuple[int, ...] = ()

    def __len__(self) -> int:
        """Number of selected points."""
        return int(self.selected.shape[0])

    def __repr__(self) -> str:
        n = self.visible.shape[0]
        return (
            f"Reduction(selected={len(self)} of {n}, visible={int(self.visible.sum())}, "
            f"gamma_v={self.gamma_v:g})"
        )


def reduce(
    points: Any,
    viewpoint: Sequence[float],
    *,
    gamma_v: Union[str, float] = "auto",
    pit_e: Sequence[float] = (0.01, 0.002, 0.001),
    tones: Sequence[float] = (1, 0.5, 0.25),
    sil_e: Sequence[float] = (1, 0.5, 0.25),
    sil_tones: Sequence[float] = (1, 0.5, 0.25),
    seed: int = 0,
    range: bool = False,
    cancel: Optional[CancelToken] = None,
) -> Reduction:
    """The Katz & Tal reduction of ``points`` seen from ``viewpoint``: pits, silhouettes, tones.

    The defaults and the result are those of ``pitsil reduce --viewpoint X,Y,Z`` (same points,
    viewpoint and seed give the same selection and labels).

    Args:
        points: (N, 3) array-like of numbers.
        viewpoint: the eye (the sensor in range mode), three numbers.
        gamma_v: γv of the visible set: ``"auto"`` (derived from the angular density) or a
            number < 0 (the paper uses −1e−5).
        pit_e: pit level divisors e_j, 0 < e <= 1. With a fixed γv, level j uses γv/e_j; with
            the automatic γv, −3e−3·0.01/e_j or 1.5·γv, the stronger (weaker on noisy scans).
        tones: fraction of each pit level kept, 0 <= tone <= 1; one per pit level.
        sil_e: silhouette level divisors s_j, 0 < s <= 1 (TPO γ = |γv|/s_j).
        sil_tones: fraction of each silhouette level kept; one per silhouette level.
        seed: seed of the per-point random draws (an integer 0 <= seed < 2**64).
        range: range data (one scan from one sensor at ``viewpoint``): V is every point.
        cancel: a :class:`CancelToken`; cancelling it (from another thread) stops the reduction
            within a few thousand hull insertions, which then raises :class:`Cancelled`.

    Returns:
        A :class:`Reduction`.

    Raises:
        ValueError: bad points, bad parameters (γv >= 0, e or tone out of range, a tone list of
            another length than its divisors), or a degenerate cloud.
        TypeError: points or parameters that are not numbers.
        Cancelled: ``cancel`` was cancelled before the reduction ended.

    Example:
        >>> import numpy as np, pitsil
        >>> i = np.arange(2000); t = i * 2.399963; z = 1 - 2 * (i + 0.5) / 2000
        >>> r = np.sqrt(1 - z * z) * (1 + 0.05 * np.sin(7 * t))  # a bumpy sphere
        >>> bumpy = np.stack([r * np.cos(t), r * np.sin(t), z], 1)
        >>> out = pitsil.reduce(bumpy, [0, 0, 5], seed=1)
        >>> 0 < len(out) < int(out.visible.sum()) < len(bumpy)
        True
        >>> bool((out.pit_level[out.selected] > 0).any())
        True
        >>> bool((pitsil.reduce(bumpy, [0, 0, 5], seed=1).selected == out.selected).all())  # seeded
        True
    """
    # A reducer's first view is the whole reduction (pitsil_core::reduce is the same call).
    d = _pitsil.Reducer(_as_array(points)).reduce(
        _as_point(viewpoint, "viewpoint"),
        _reduce_options(gamma_v, pit_e, tones, sil_e, sil_tones, seed, range),
        _native_token(cancel),
    )
    return _reduction(d)


Cancelled = _pitsil.Cancelled
Cancelled.__doc__ = """A reduction stopped because its :class:`CancelToken` was cancelled.

Example:
    >>> import pitsil
    >>> issubclass(pitsil.Cancelled, Exception)
    True
"""
Cancelled.__module__ = "pitsil"


class CancelToken:
    """A flag that stops the reductions it is given (``cancel=`` of :func:`reduce`,
    :func:`preview` and the :class:`Reducer`'s methods), for a view the user has left.

    Cancel it from another thread while the reduction runs (the GIL is released meanwhile): the
    reduction stops before its next hull or within a few thousand insertions of the current one
    and raises :class:`Cancelled`. A cancelled token stays cancelled; use a new one per view.

    Example:
        >>> import numpy as np, pitsil
        >>> token = pitsil.CancelToken()
        >>> token.cancel()
        >>> token.cancelled
        True
        >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
        >>> try:
        ...     pitsil.reduce(cube, [0.5, 0.5, 5.0], cancel=token)
        ... except pitsil.Cancelled:
        ...     print("cancelled")
        cancelled
    """

    def __init__(self) -> None:
        self._native = _pitsil.CancelToken()

    def cancel(self) -> None:
        """Asks every reduction holding this token to stop."""
        self._native.cancel()

    @property
    def cancelled(self) -> bool:
        """Whether :meth:`cancel` was called."""
        return bool(self._native.is_cancelled())

    def __repr__(self) -> str:
        return f"CancelToken(cancelled={self.cancelled})"


def _native_token(cancel: Optional[CancelToken]) -> Any:
    """The native token of ``cancel=`` (None for none)."""
    if cancel is None:
        return None
    if not isinstance(cancel, CancelToken):
        raise TypeError(f"cancel must be a pitsil.CancelToken or None, got {cancel!r}")
    return cancel._native


def _reduce_options(
    gamma_v: Union[str, float],
    pit_e: Sequence[float],
    tones: Sequence[float],
    sil_e: Sequence[float],
    sil_tones: Sequence[float],
    seed: int,
    range: bool,
) -> Tuple[Optional[float], List[float], List[float], List[float], List[float], int, bool]:
    """The keyword arguments of :func:`reduce`, checked, in the native module's order."""
    if isinstance(gamma_v, str):
        if gamma_v.strip().lower() != "auto":
            raise ValueError(f"gamma_v must be 'auto' or a number < 0, got {gamma_v!r}")
        g: Optional[float] = None
    else:
        g = _as_number(gamma_v, "gamma_v")
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    if not 0 <= int(seed) < 2**64:
        raise ValueError(f"seed must satisfy 0 <= seed < 2**64, got {seed}")
    return (
        g,
        _as_numbers(pit_e, "pit_e"),
        _as_numbers(tones, "tones"),
        _as_numbers(sil_e, "sil_e"),
        _as_numbers(sil_tones, "sil_tones"),
        int(seed),
        bool(range),
    )


def _factor(factor: Any) -> int:
    """A preview's subsample factor: an integer >= 1."""
    if isinstance(factor, (bool, np.bool_)) or not isinstance(factor, (int, np.integer)):
        raise TypeError(f"factor must be an integer, got {factor!r}")
    if not 1 <= int(factor) < 2**32:
        raise ValueError(f"factor must satisfy 1 <= factor < 2**32, got {factor}")
    return int(factor)


def _reduction(d: Mapping[str, Any]) -> Reduction:
    return Reduction(
        selected=d["selected"],
        visible=d["visible"],
        pit_level=d["pit_level"],
        sil_level=d["sil_level"],
        gamma_v=float(d["gamma_v"]),
        pit_counts=tuple(d["pit_counts"]),
        sil_counts=tuple(d["sil_counts"]),
    )


@dataclass(frozen=True)
class Preview:
    """The result of :func:`preview`: the reduction of a seeded subsample of the cloud.

    Attributes:
        subsample: ascending ``uint32`` indices (into the cloud) of the subsample: the first
            ⌈N / factor⌉ points of a permutation drawn from the seed, the same for every
            viewpoint.
        selected: ascending ``uint32`` indices (into the cloud) of the kept points.
        reduction: the :class:`Reduction` of the subsample as a cloud of its own (its arrays
            have one entry per subsample point; its γv is the subsample's).

    Example:
        >>> import numpy as np, pitsil
        >>> i = np.arange(16000); t = i * 2.399963; z = 1 - 2 * (i + 0.5) / 16000
        >>> r = np.sqrt(1 - z * z) * (1 + 0.05 * np.sin(7 * t))
        >>> bumpy = np.stack([r * np.cos(t), r * np.sin(t), z], 1)
        >>> p = pitsil.preview(bumpy, [0, 0, 5], factor=16)
        >>> len(p.subsample), p.reduction.visible.shape
        (1000, (1000,))
        >>> bool(np.isin(p.selected, p.subsample).all())
        True
    """

    subsample: np.ndarray
    selected: np.ndarray
    reduction: Reduction

    def kept_fraction(self) -> float:
        """The fraction of the subsample that is kept, to compare with a full reduction's.

        Example:
            >>> import numpy as np, pitsil
            >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
            >>> pitsil.preview(cube, [0.5, 0.5, 5.0], factor=1, range=True).kept_fraction() <= 1.0
            True
        """
        n = int(self.subsample.shape[0])
        return int(self.selected.shape[0]) / n if n else 0.0

    def __len__(self) -> int:
        """Number of selected points."""
        return int(self.selected.shape[0])

    def __repr__(self) -> str:
        return (
            f"Preview(selected={len(self)} of a subsample of {self.subsample.shape[0]}, "
            f"gamma_v={self.reduction.gamma_v:g})"
        )


def _preview(d: Mapping[str, Any]) -> Preview:
    return Preview(subsample=d["subsample"], selected=d["selected"], reduction=_reduction(d["reduction"]))


def preview(
    points: Any,
    viewpoint: Sequence[float],
    *,
    factor: int = 16,
    gamma_v: Union[str, float] = "auto",
    pit_e: Sequence[float] = (0.01, 0.002, 0.001),
    tones: Sequence[float] = (1, 0.5, 0.25),
    sil_e: Sequence[float] = (1, 0.5, 0.25),
    sil_tones: Sequence[float] = (1, 0.5, 0.25),
    seed: int = 0,
    range: bool = False,
    cancel: Optional[CancelToken] = None,
) -> Preview:
    """A quick preview of :func:`reduce`: the reduction of a seeded 1/``factor`` subsample.

    The subsample is the same for every viewpoint (it depends on the number of points, the
    factor and the seed only), so previews of a camera's successive views do not flicker. It is
    reduced as a cloud of its own, with the automatic γv and levels of its own density (the pit
    levels reading the full cloud's noise, so that a noisy scan's preview shows its noise pits
    too), and its kept fraction is close to the full reduction's (``pitsil reduce --preview F`` gives the same
    selection). The keyword arguments are :func:`reduce`'s, plus ``factor`` (an integer >= 1;
    1 previews the whole cloud).

    Returns:
        A :class:`Preview`.

    Raises:
        ValueError: as :func:`reduce`, or a factor below 1.
        TypeError: as :func:`reduce`, or a factor that is not an integer.

    Example:
        >>> import numpy as np, pitsil
        >>> i = np.arange(32000); t = i * 2.399963; z = 1 - 2 * (i + 0.5) / 32000
        >>> r = np.sqrt(1 - z * z) * (1 + 0.05 * np.sin(7 * t))
        >>> bumpy = np.stack([r * np.cos(t), r * np.sin(t), z], 1)
        >>> full = pitsil.reduce(bumpy, [0, 0, 5])
        >>> p = pitsil.preview(bumpy, [0, 0, 5], factor=16)
        >>> 0.5 < p.kept_fraction() / (len(full) / len(bumpy)) < 2
        True
    """
    d = _pitsil.Reducer(_as_array(points)).preview(
        _as_point(viewpoint, "viewpoint"),
        _factor(factor),
        _reduce_options(gamma_v, pit_e, tones, sil_e, sil_tones, seed, range),
        _native_token(cancel),
    )
    return _preview(d)


class Reducer:
    """One cloud reduced from successive viewpoints (a camera orbiting it), faster than calling
    :func:`reduce` for each view.

    The points are converted and checked once; the merging of exact duplicates and the
    measurement of the cloud's noise happen at the first view; the direction order, the rays and
    every worker's hull memory are kept from one view to the next, and :meth:`preview` keeps a
    reducer of its subsample the same way. Each result is exactly :func:`reduce`'s (or
    :func:`preview`'s) for the same points and arguments. The reducer holds about as much memory
    between views as one reduction needs at its peak; delete it to free that. One call at a time:
    a second thread calling the same reducer while it works gets a ``RuntimeError``.

    Args:
        points: (N, 3) array-like of finite numbers.

    Raises:
        ValueError: bad points (a non-finite value names its row).
        TypeError: points that are not numbers.

    Example:
        >>> import numpy as np, pitsil
        >>> i = np.arange(4000); t = i * 2.399963; z = 1 - 2 * (i + 0.5) / 4000
        >>> r = np.sqrt(1 - z * z) * (1 + 0.05 * np.sin(7 * t))
        >>> bumpy = np.stack([r * np.cos(t), r * np.sin(t), z], 1)
        >>> reducer = pitsil.Reducer(bumpy)
        >>> for a in np.radians([0, 2, 4]):
        ...     eye = [5 * np.sin(a), 0, 5 * np.cos(a)]
        ...     out = reducer.reduce(eye, seed=1)
        ...     assert (out.selected == pitsil.reduce(bumpy, eye, seed=1).selected).all()
        >>> len(reducer)
        4000
    """

    def __init__(self, points: Any) -> None:
        self._native = _pitsil.Reducer(_as_array(points))

    def __len__(self) -> int:
        """Number of points."""
        return len(self._native)

    def __repr__(self) -> str:
        return f"Reducer({len(self)} points)"

    def __reduce__(self) -> Tuple[Any, Tuple[np.ndarray]]:
        # Pickled as its points; the kept work is redone at the first view after unpickling.
        return (Reducer, (self._native.points(),))

    def reduce(
        self,
        viewpoint: Sequence[float],
        *,
        gamma_v: Union[str, float] = "auto",
        pit_e: Sequence[float] = (0.01, 0.002, 0.001),
        tones: Sequence[float] = (1, 0.5, 0.25),
        sil_e: Sequence[float] = (1, 0.5, 0.25),
        sil_tones: Sequence[float] = (1, 0.5, 0.25),
        seed: int = 0,
        range: bool = False,
        cancel: Optional[CancelToken] = None,
    ) -> Reduction:
        """:func:`reduce` of the reducer's points from ``viewpoint`` (the same arguments).

        Example:
            >>> import numpy as np, pitsil
            >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
            >>> bool(pitsil.Reducer(cube).reduce([0.5, 0.5, 5.0], range=True).visible.all())
            True
        """
        d = self._native.reduce(
            _as_point(viewpoint, "viewpoint"),
            _reduce_options(gamma_v, pit_e, tones, sil_e, sil_tones, seed, range),
            _native_token(cancel),
        )
        return _reduction(d)

    def preview(
        self,
        viewpoint: Sequence[float],
        *,
        factor: int = 16,
        gamma_v: Union[str, float] = "auto",
        pit_e: Sequence[float] = (0.01, 0.002, 0.001),
        tones: Sequence[float] = (1, 0.5, 0.25),
        sil_e: Sequence[float] = (1, 0.5, 0.25),
        sil_tones: Sequence[float] = (1, 0.5, 0.25),
        seed: int = 0,
        range: bool = False,
        cancel: Optional[CancelToken] = None,
    ) -> Preview:
        """:func:`preview` of the reducer's points from ``viewpoint`` (the same arguments); the
        subsample's reducer is kept while ``factor`` and ``seed`` stay the same.

        Example:
            >>> import numpy as np, pitsil
            >>> i = np.arange(16000); t = i * 2.399963; z = 1 - 2 * (i + 0.5) / 16000
            >>> r = np.sqrt(1 - z * z) * (1 + 0.05 * np.sin(7 * t))
            >>> bumpy = np.stack([r * np.cos(t), r * np.sin(t), z], 1)
            >>> reducer = pitsil.Reducer(bumpy)
            >>> p = reducer.preview([0, 0, 5])
            >>> bool((p.selected == pitsil.preview(bumpy, [0, 0, 5]).selected).all())
            True
        """
        d = self._native.preview(
            _as_point(viewpoint, "viewpoint"),
            _factor(factor),
            _reduce_options(gamma_v, pit_e, tones, sil_e, sil_tones, seed, range),
            _native_token(cancel),
        )
        return _preview(d)


def view_point(
    points: Any,
    azimuth: float = 0.0,
    elevation: float = 0.0,
    distance: float = DEFAULT_VIEW_DISTANCE,
    up: str = "y",
) -> Tuple[float, float, float]:
    """The viewpoint of ``pitsil reduce --view AZ,EL,DIST --up UP`` for ``points``.

    ``distance`` bounding-box diagonals from the centre of the bounding box of the finite rows
    (rows with NaN or inf are ignored, so ``Cloud.points`` can be passed as it is), in the
    direction given by ``azimuth`` (about the ``up`` axis) and ``elevation`` (from the plane
    normal to it) in degrees. With ``up="y"``: (0, 0) looks from +Z toward −Z, azimuth 90 from
    +X, elevation 90 from +Y; with ``up="z"``, (0, 0) looks from +X. ``up`` is one of ``x``,
    ``y``, ``z``, ``-x``, ``-y``, ``-z``. ``view_point(cloud.points, up=cloud.up)`` is the
    default view the CLI uses for a file without sensor positions when no viewpoint is given.

    Example:
        >>> import numpy as np, pitsil
        >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
        >>> [round(c, 3) for c in pitsil.view_point(cube)]  # 1.5 diagonals in front (+Z)
        [0.5, 0.5, 3.098]
        >>> [round(c, 3) for c in pitsil.view_point(cube, azimuth=90)]  # from +X
        [3.098, 0.5, 0.5]
    """
    a = _as_array(points, allow_nonfinite=True)
    return tuple(
        _pitsil.view_point(
            a,
            _as_number(azimuth, "azimuth"),
            _as_number(elevation, "elevation"),
            _as_number(distance, "distance"),
            str(up),
        )
    )  # type: ignore[return-value]


@dataclass(frozen=True)
class Scan:
    """One scan of a file: a range of records and, for range data, its sensor pose.

    Attributes:
        start: first record of the scan (index into ``Cloud.points``).
        stop: one past its last record (``Cloud.points[start:stop]``).
        sensor: the sensor position, or None when the file gives none.
        rotation: the sensor's 3x3 rotation (rows), or None.
        grid: (rows, columns) of an organized scan, or None.
        name: the scan's name in the file, or None.

    Example:
        >>> import pitsil
        >>> s = pitsil.Scan(start=100, stop=150, sensor=(0.0, 0.0, 1.5))
        >>> s.stop - s.start, s.grid
        (50, None)
    """

    start: int
    stop: int
    sensor: Optional[Tuple[float, float, float]] = None
    rotation: Optional[Tuple[Tuple[float, float, float], ...]] = None
    grid: Optional[Tuple[int, int]] = None
    name: Optional[str] = None


@dataclass(frozen=True)
class Cloud:
    """A point-cloud file read by :func:`read`.

    Attributes:
        points: (N, 3) ``float64`` array, one row per record in file order; rows of invalid
            records (NaN pixels, zero-range returns) are NaN, as the file has them.
        attributes: per-point attributes by name (``red``, ``intensity``, ``nx``, ...), each a
            ``float64`` array of N values.
        scans: the file's scans (:class:`Scan`); empty for files without scan structure.
        format: the file's format name (``ply``, ``laz``, ``e57``, ...).
        grid: (rows, columns) of an organized cloud, or None.
        viewpoint: the sensor position of the file's only scan (PCD ``VIEWPOINT``, a single
            posed E57 or PTX scan), or None.
        up: the file's up axis (``"z"`` for LAS/LAZ, E57, PTX and KITTI ``.bin``; from the
            sensor orientation for PCD; ``"y"`` for the others), as ``pitsil info`` reports it.
        range_data: the file holds range scans that ``pitsil reduce FILE`` reduces from their
            sensors when no viewpoint is given (E57 scans with poses, PTX, organized PCD).

    Example:
        >>> import numpy as np, os, pitsil, tempfile
        >>> path = os.path.join(tempfile.mkdtemp(), "two.xyz")
        >>> pitsil.write(path, [[0, 0, 0], [1, 2, 3]], {"intensity": [0.5, 0.25]})
        >>> cloud = pitsil.read(path)
        >>> cloud
        Cloud(2 points, format='xyz', attributes=['intensity'], scans=0)
        >>> cloud.points[1].tolist(), cloud.up, cloud.range_data
        ([1.0, 2.0, 3.0], 'y', False)
    """

    points: np.ndarray
    attributes: Dict[str, np.ndarray] = field(default_factory=dict)
    scans: Tuple[Scan, ...] = ()
    format: str = ""
    grid: Optional[Tuple[int, int]] = None
    viewpoint: Optional[Tuple[float, float, float]] = None
    up: str = "y"
    range_data: bool = False

    def __len__(self) -> int:
        """Number of records."""
        return int(self.points.shape[0])

    def __repr__(self) -> str:
        return (
            f"Cloud({len(self)} points, format={self.format!r}, "
            f"attributes={list(self.attributes)}, scans={len(self.scans)})"
        )


def _tuple(v: Any) -> Any:
    """A list from the native module as a tuple (None stays None)."""
    return None if v is None else tuple(v)


def read(path: PathLike) -> Cloud:
    """Reads a point-cloud file: PLY, XYZ/TXT/CSV, PTS, OBJ, OFF, PTX, PCD, LAS, LAZ, E57, BIN
    (``.gz`` for text formats and PLY), the format chosen by the extension as the CLI does.

    Raises:
        FileNotFoundError, IsADirectoryError, PermissionError: the file cannot be opened.
        ValueError: the file is malformed, truncated or of an unknown format (the message names
            the file, the problem and, where known, the line or byte offset).
        OSError: another I/O failure.

    Example:
        >>> import os, pitsil, tempfile
        >>> folder = tempfile.mkdtemp()
        >>> pitsil.write(os.path.join(folder, "c.ply"), [[0, 0, 0], [1, 0, 0], [0, 1, 0]])
        >>> len(pitsil.read(os.path.join(folder, "c.ply")))
        3
        >>> open(os.path.join(folder, "notes.foo"), "w").write("1 2 3")
        5
        >>> pitsil.read(os.path.join(folder, "notes.foo"))  # doctest: +ELLIPSIS
        Traceback (most recent call last):
            ...
        ValueError: ...notes.foo: unknown point-cloud format: extension '.foo' ...
    """
    p = os.fspath(path)
    if not isinstance(p, str):
        p = os.fsdecode(p)
    if not os.path.exists(p):
        raise FileNotFoundError(2, "no such file", p)
    if os.path.isdir(p):
        raise IsADirectoryError(21, "is a directory, not a point-cloud file", p)
    if not os.access(p, os.R_OK):
        raise PermissionError(13, "permission denied", p)
    d = _pitsil.read(p)
    scans = tuple(
        Scan(
            start=s["start"],
            stop=s["stop"],
            sensor=_tuple(s["sensor"]),
            rotation=None if s["rotation"] is None else tuple(tuple(r) for r in s["rotation"]),
            grid=_tuple(s["grid"]),
            name=s["name"],
        )
        for s in d["scans"]
    )
    return Cloud(
        points=d["points"],
        attributes=dict(d["attributes"]),
        scans=scans,
        format=d["format"],
        grid=_tuple(d["grid"]),
        viewpoint=_tuple(d["viewpoint"]),
        up=d["up"],
        range_data=bool(d["range_data"]),
    )


def write(
    path: PathLike,
    points: Any,
    attributes: Optional[Mapping[str, Any]] = None,
    *,
    ascii: bool = False,
) -> None:
    """Writes ``points`` (and per-point ``attributes``) in the CLI's output formats.

    The format comes from the extension: ``.ply`` (binary little endian, or ASCII with
    ``ascii=True``), ``.xyz``/``.txt`` (space separated), ``.csv`` (with a header line),
    ``.las``/``.laz``. Attributes are one number per point; colour columns (``red``, ``green``,
    ``blue``, ``alpha``) holding integers 0-255 are written as bytes, everything else as float64.
    The file is written to a temporary file and renamed, so a failure leaves no partial file.
    Rows may be NaN (LAS/LAZ leave them out, since LAS cannot hold them).

    Raises:
        ValueError: bad points or attributes, an unknown or read-only format.
        TypeError: points or attributes that are not numbers.
        OSError: the file cannot be written.

    Example:
        >>> import numpy as np, os, pitsil, tempfile
        >>> path = os.path.join(tempfile.mkdtemp(), "labelled.csv")
        >>> pitsil.write(path, np.zeros((2, 3)), {"red": [255, 0], "selected": [1, 0]})
        >>> open(path).readline().strip()
        'x,y,z,red,selected'
        >>> pitsil.write(path + ".e57", np.zeros((2, 3)))  # doctest: +ELLIPSIS
        Traceback (most recent call last):
            ...
        ValueError: ...
    """
    a = _as_array(points, allow_nonfinite=True)
    names: List[str] = []
    cols: List[np.ndarray] = []
    for name, values in (attributes or {}).items():
        if not isinstance(name, str):
            raise TypeError(f"attribute names must be strings, got {name!r}")
        v = np.asarray(values)
        if v.dtype.kind not in "biuf":
            raise TypeError(f"attribute {name!r} must hold numbers, got dtype {v.dtype}")
        if v.shape != (a.shape[0],):
            raise ValueError(f"attribute {name!r} must have shape ({a.shape[0]},), got {v.shape}")
        if name.lower() in ("x", "y", "z") or not name or any(c.isspace() for c in name):
            raise ValueError(f"attribute name {name!r} is empty, x/y/z or has spaces")
        names.append(name)
        cols.append(np.ascontiguousarray(v, dtype=np.float64))
    if len(set(n.lower() for n in names)) != len(names):
        raise ValueError(f"attribute names repeat: {names}")
    p = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(p))
    if not os.path.isdir(folder):
        raise FileNotFoundError(2, "the output folder does not exist", folder)
    _pitsil.write(p, a, names, cols, bool(ascii))
