"""The immutable model of one serial chain: limits, forward kinematics, Jacobian."""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cogbaxter._core import kinematics as _kin


def _text(value: object, name: str) -> bytes:
    """A str argument as the UTF-8 bytes the compiled loader takes. Lone surrogates pass
    through as bytes that are not UTF-8, which the loader reports with their line and column.
    """
    if not isinstance(value, str):
        raise TypeError(f"{name}: expected a str, got {type(value).__name__}")
    return value.encode("utf-8", "surrogatepass")


class Chain:
    """The links of a URDF from a base link (excluded) down to a tip link (included).

    A chain is immutable, so it may be shared freely, also between threads. Its methods accept
    any finite configuration (limits are not enforced by forward kinematics) and return new
    arrays. Build one with :meth:`from_urdf` or :func:`cogbaxter.kinematics.baxter_chain`.

    Errors: a bad argument (wrong shape, NaN, wrong dtype, non-contiguous array) raises
    ``ValueError`` or ``TypeError`` naming the argument; a problem with the model (unreadable
    file, malformed XML with its line and column, unknown link, tip not below the base)
    raises :class:`cogbaxter.CogbaxterError`.
    """

    __slots__ = ("_core",)

    def __init__(self, core: _kin.Chain) -> None:
        """Wraps a compiled chain; use :meth:`from_urdf` or :meth:`from_urdf_string`."""
        self._core = core

    @classmethod
    def from_urdf(cls, path: str | os.PathLike[str], base: str, tip: str) -> Chain:
        """Reads the chain ``base`` -> ``tip`` from a URDF file."""
        if not isinstance(path, str | os.PathLike):
            raise TypeError(f"path: expected a str or a path, got {type(path).__name__}")
        return cls(
            _kin.Chain.from_urdf_file(os.fsencode(path), _text(base, "base"), _text(tip, "tip"))
        )

    @classmethod
    def from_urdf_string(cls, xml: str, base: str, tip: str, source: str = "<string>") -> Chain:
        """Parses the chain ``base`` -> ``tip`` from URDF text; ``source`` names it in errors."""
        return cls(
            _kin.Chain.from_urdf_string(
                _text(xml, "xml"), _text(base, "base"), _text(tip, "tip"), _text(source, "source")
            )
        )

    @property
    def base(self) -> str:
        """Name of the base link; poses are expressed in its frame."""
        return self._core.base

    @property
    def tip(self) -> str:
        """Name of the tip link, whose pose :meth:`fk` returns."""
        return self._core.tip

    @property
    def source(self) -> str:
        """Where the URDF came from (its path, or the ``source`` given with the text)."""
        return self._core.source

    @property
    def num_joints(self) -> int:
        """Number of movable joints: the length of a configuration."""
        return self._core.num_joints

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Movable joints in chain order, the order of a configuration's entries."""
        return tuple(self._core.joint_names)

    @property
    def link_names(self) -> tuple[str, ...]:
        """Every link on the path from the base (excluded) to the tip (last)."""
        return tuple(self._core.link_names)

    @property
    def lower(self) -> NDArray[np.float64]:
        """Lower position limits (rad or m; ``-inf`` for continuous joints)."""
        return self._core.lower

    @property
    def upper(self) -> NDArray[np.float64]:
        """Upper position limits (rad or m; ``inf`` for continuous joints)."""
        return self._core.upper

    @property
    def velocity_limits(self) -> NDArray[np.float64]:
        """Velocity limits from the URDF (rad/s or m/s)."""
        return self._core.velocity_limits

    @property
    def effort_limits(self) -> NDArray[np.float64]:
        """Effort limits from the URDF (N m or N)."""
        return self._core.effort_limits

    @property
    def reach(self) -> float:
        """Upper bound on the distance from the first joint to the tip, in metres."""
        return self._core.reach

    def mid_configuration(self) -> NDArray[np.float64]:
        """The configuration halfway between the limits (0 for unlimited joints)."""
        return self._core.mid_configuration()

    def link_index(self, link: str) -> int:
        """Row of ``link`` in :meth:`link_poses`; raises CogbaxterError if not on the chain."""
        return self._core.link_index(link)

    def fk(self, q: ArrayLike) -> NDArray[np.float64]:
        """Forward kinematics: ``X_BaseTip``, the 4x4 pose of the tip at configuration ``q``."""
        return self._core.fk(q)

    def fk_batch(self, q: ArrayLike, out: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
        """Forward kinematics of many configurations at once.

        Args:
            q: (N, num_joints) configurations.
            out: optional (N, 4, 4) float64 C-contiguous array to write into (reused buffers
                avoid an allocation per call).

        Returns:
            (N, 4, 4) tip poses (``out`` itself when given). The GIL is released meanwhile.
        """
        return self._core.fk_batch(q, out)

    def link_poses(self, q: ArrayLike) -> NDArray[np.float64]:
        """Poses in the base frame of every link of :attr:`link_names`, shape (L, 4, 4)."""
        return self._core.link_poses(q)

    def jacobian(self, q: ArrayLike) -> NDArray[np.float64]:
        """The 6 x num_joints geometric Jacobian of the tip at ``q``.

        Rows 0-2 are the tip origin's linear velocity, rows 3-5 its angular velocity, both in
        the base frame (KDL's convention).
        """
        return self._core.jacobian(q)

    def __repr__(self) -> str:
        return f"Chain({self.base!r} -> {self.tip!r}, {self.num_joints} joints, {self.source!r})"
