"""Behaviour shared by the matrix group value types: storage, validation, batching, composition.

Each concrete group is a frozen dataclass with one field ``matrix``; this mixin supplies what does not
depend on the group (no group is a subclass of another).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, ClassVar, Iterator, Sequence

import numpy as np

from ._checks import SpatialInputError, as_float_array

if TYPE_CHECKING:  # (typing.Self is Python 3.11+; typing_extensions is not a dependency at run time)
    from typing_extensions import Self

__all__ = ["MatrixGroupMixin", "fmt_vector"]



def fmt_vector(v: np.ndarray) -> str:
    """``[0.1, -2, 3.142]``: a short, readable rendering of a 1-D array."""
    return "[" + ", ".join(f"{x + 0.0:.4g}" for x in np.asarray(v, dtype=float).ravel()) + "]"  # no "-0"


def _batch_shape_tuple(batch_shape: int | Sequence[int]) -> tuple[int, ...]:
    shape = (batch_shape,) if isinstance(batch_shape, (int, np.integer)) else tuple(batch_shape)
    if not all(isinstance(n, (int, np.integer)) and n >= 0 for n in shape):
        raise SpatialInputError(f"batch_shape must be a tuple of non-negative ints; got {batch_shape!r}")
    return tuple(int(n) for n in shape)


class MatrixGroupMixin:
    """Shared methods; a subclass sets ``_ROT_DIM`` (2 or 3) and ``_RIGID`` (has a translation column)."""

    _ROT_DIM: ClassVar[int]
    _RIGID: ClassVar[bool]
    __array_ufunc__ = None  # make ``ndarray @ group`` defer to us (and fail clearly) instead of broadcasting
    matrix: np.ndarray

    @classmethod
    def _dim(cls) -> int:
        return cls._ROT_DIM + (1 if cls._RIGID else 0)

    def __post_init__(self) -> None:
        n = self._dim()
        m = np.array(as_float_array(self.matrix, f"{type(self).__name__}.matrix", (n, n)), copy=True)
        m.setflags(write=False)
        object.__setattr__(self, "matrix", m)

    @classmethod
    def identity(cls, batch_shape: int | Sequence[int] = ()) -> Self:
        """The identity element, repeated over ``batch_shape``: matrix shape ``(*batch_shape, n, n)``."""
        n = cls._dim()
        return cls(np.broadcast_to(np.eye(n), _batch_shape_tuple(batch_shape) + (n, n)))  # type: ignore[call-arg]

    @classmethod
    def from_matrix(cls, matrix: Any, *, atol: float = 1e-9) -> Self:
        """Validated construction: shape ``(*batch, n, n)``, orthonormal rotation block with det +1 (to ``atol``)."""
        name = f"{cls.__name__}.from_matrix"
        n, k = cls._dim(), cls._ROT_DIM
        m = as_float_array(matrix, f"{name}: matrix", (n, n))
        if not np.all(np.isfinite(m)):
            raise SpatialInputError(f"{name}: matrix has non-finite entries")
        if m.size:
            R = m[..., :k, :k]
            orth = float(np.max(np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(k))))
            det = np.linalg.det(R)
            det_dev = float(np.max(np.abs(det - 1.0)))
            if orth > atol or det_dev > atol:
                raise SpatialInputError(
                    f"{name}: rotation block is not a rotation: max |RᵀR − I| = {orth:.3g}, "
                    f"max |det R − 1| = {det_dev:.3g} (tolerance atol={atol:g}); a rotation is orthonormal "
                    "with det +1"
                )
            if cls._RIGID:
                bottom = np.zeros(n)
                bottom[-1] = 1.0
                row_dev = float(np.max(np.abs(m[..., -1, :] - bottom)))
                if row_dev > atol:
                    raise SpatialInputError(
                        f"{name}: last row must be {fmt_vector(bottom)}; max deviation {row_dev:.3g} "
                        f"(tolerance atol={atol:g})"
                    )
        return cls(m)  # type: ignore[call-arg]

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Leading batch dimensions ``batch`` of ``matrix: (*batch, n, n)``."""
        return tuple(self.matrix.shape[:-2])

    def as_matrix(self) -> np.ndarray:
        """The (read-only) matrix: ``(*batch, n, n)``."""
        return self.matrix

    def __getitem__(self, index: Any) -> Self:
        """Index the batch dimensions only: ``Ts[0]``, ``Ts[:, 1]``; the matrix dimensions are kept."""
        if not self.batch_shape:
            raise TypeError(f"cannot index an unbatched {type(self).__name__} (batch_shape == ())")
        idx = index if isinstance(index, tuple) else (index,)
        return type(self)(self.matrix[idx + (slice(None), slice(None))])  # type: ignore[call-arg]

    def __len__(self) -> int:
        if not self.batch_shape:
            raise TypeError(f"len() of an unbatched {type(self).__name__} (batch_shape == ())")
        return self.batch_shape[0]

    def __iter__(self) -> Iterator[Self]:
        for i in range(len(self)):
            yield self[i]

    def __matmul__(self, other: Any) -> Self:
        """Group composition with batch broadcasting: ``T_a_c = T_a_b @ T_b_c`` (same group only)."""
        if type(other) is not type(self):
            raise TypeError(
                f"{type(self).__name__} @ {type(other).__name__} is not defined: '@' composes two "
                f"{type(self).__name__}s; use .apply(points) to transform points"
            )
        return type(self)(self.matrix @ other.matrix)  # type: ignore[call-arg]

    def __rmatmul__(self, other: Any) -> Any:
        raise TypeError(
            f"{type(other).__name__} @ {type(self).__name__} is not defined; use "
            f"{type(self).__name__}.apply(points) or .as_matrix()"
        )

    def _repr_fields(self) -> str:  # overridden per group, unbatched case
        raise NotImplementedError

    def __repr__(self) -> str:
        if self.batch_shape:
            return f"{type(self).__name__}(batch_shape={self.batch_shape})"
        return f"{type(self).__name__}({self._repr_fields()})"
