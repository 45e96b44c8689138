"""kinetree: exact, batched forward kinematics of robot mechanisms.

``kinetree.load(source)`` gives a :class:`Robot`; ``robot.fk(q)`` the base-frame pose of every link;
``kinetree.compile(robot, link)`` the compiled engine a control or optimisation loop holds.
Names are imported on first use, so ``import kinetree`` stays light (no numpy until needed).
Conventions (frames, q layout per joint type, quaternion order, units): docs/conventions.md.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from kinetree._errors import (
    ConfigurationError,
    Diagnostic,
    KinetreeError,
    MissingDependencyError,
    ModelError,
    NameNotFoundError,
    URDFError,
)
from kinetree._lazy import lazy_exports

__version__ = "0.1.0"

__all__ = [
    "ConfigurationError",
    "Diagnostic",
    "Joint",
    "JointType",
    "KinetreeError",
    "MissingDependencyError",
    "ModelError",
    "NameNotFoundError",
    "Robot",
    "URDFError",
    "compile",
    "load",
    "view",
]

_LAZY = {
    "load": "kinetree._load",
    "compile": "kinetree.engine._compiled",
    "Robot": "kinetree.model",
    "Joint": "kinetree.joints",
    "JointType": "kinetree.joints",
    "view": "kinetree.viewer",
}

if TYPE_CHECKING:
    from kinetree._load import load
    from kinetree.engine._compiled import compile
    from kinetree.joints import Joint, JointType
    from kinetree.model import Robot
    from kinetree.viewer import view


__getattr__, __dir__ = lazy_exports(__name__, _LAZY)
