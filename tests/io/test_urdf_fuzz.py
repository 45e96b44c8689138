"""Mutation fuzzing of real robot descriptions (issue 14): every mutated URDF either loads, with finite poses
over its limits on the reference and the compiled path alike and ``check_urdf_string`` finding no error, or is
refused with kinetree's own error (and then ``check_urdf_string`` names an error too).

The mutations start from every URDF of example-robot-data and the bundled robots: a number replaced by a
boundary value (1e308, 1e200, 1e-320, -0, inf, nan, an empty or doubled list), an element deleted or repeated,
a name changed into another one that exists (cycles, two parents, missing links), a joint type or a mimic
changed, bytes cut or flipped. ``KINETREE_FUZZ=N`` runs N mutations instead of the CI's few thousand
(``KINETREE_FUZZ_SEED`` picks another stream); a failure names the seed, the source and the mutation.
"""

from __future__ import annotations

import os
import random
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from kinetree import KinetreeError, Robot
from kinetree.io.urdf import check_urdf_string, parse_urdf_string
from kinetree.robots import bundled_path

from ..conftest import CORPUS

COUNT = int(os.environ.get("KINETREE_FUZZ", "2400"))
SEED = int(os.environ.get("KINETREE_FUZZ_SEED", "20261215"))
SHARDS = 8  # the mutations split over a few test cases, so that a failure shows which ones ran

BOUNDARY = ["1e308", "-1e308", "1.7976931348623157e308", "1e200", "-1e200", "1e150", "1e151", "1e-320", "-0",
            "0", "inf", "-inf", "nan", "", " ", "1e", "0x10", "1_0", "1,5", "3.14159265358979", "-3.14159265358979",
            "1e308 1e308 1e308", "1 2", "1 2 3 4", "NaN 0 0", "٣", "1e400"]
NAMES = re.compile(r'(?:link|joint|parent|child|name)="([^"]*)"')
ATTRIBUTE = re.compile(r'="([^"]*)"')
ELEMENT = re.compile(r"<(joint|link|limit|mimic|origin|parent|child|axis|inertial|robot)\b[^>]*?(?:/>|>.*?</\1>)",
                     re.DOTALL)
TYPES = ["revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical", "Revolute", ""]


def _sources() -> list[tuple[str, str]]:
    paths = list(CORPUS) + [bundled_path(name) for name in ("planar_3r", "lecture_chain", "scara", "urdf_exercise")]
    return [(Path(p).name, Path(p).read_text(encoding="utf-8")) for p in paths]


SOURCES = _sources()


def _replace(text: str, match: re.Match, group: int, value: str) -> str:
    return text[:match.start(group)] + value + text[match.end(group):]


def mutate(text: str, rng: random.Random) -> tuple[str, str]:
    """One mutation of ``text``: ``(mutated text, what was done)``."""
    kind = rng.choice(["number", "number", "number", "delete", "repeat", "rename", "type", "mimic", "bytes"])
    pattern = {"number": ATTRIBUTE, "delete": ELEMENT, "repeat": ELEMENT, "rename": NAMES,
               "type": re.compile(r'type="([^"]*)"')}.get(kind)
    if pattern is not None and pattern.search(text) is None:  # (an earlier cut took them all)
        kind = "bytes"
    if kind == "number":
        matches = list(ATTRIBUTE.finditer(text))
        m = rng.choice(matches)
        value = rng.choice(BOUNDARY)
        if rng.random() < 0.5:  # one number of a list, e.g. the x of xyz
            parts = m.group(1).split() or [""]
            parts[rng.randrange(len(parts))] = value
            value = " ".join(parts)
        return _replace(text, m, 1, value), f"attribute at {m.start(1)} = {value!r}"
    if kind in ("delete", "repeat"):
        m = rng.choice(list(ELEMENT.finditer(text)))
        middle = "" if kind == "delete" else m.group(0) + m.group(0)
        return text[:m.start()] + middle + text[m.end():], f"{kind} <{m.group(1)}> at {m.start()}"
    if kind == "rename":
        matches = list(NAMES.finditer(text))
        m = rng.choice(matches)
        other = rng.choice(matches).group(1)
        return _replace(text, m, 1, other), f"name at {m.start(1)} = {other!r}"
    if kind == "type":
        matches = list(re.finditer(r'type="([^"]*)"', text))
        m = rng.choice(matches)
        value = rng.choice(TYPES)
        return _replace(text, m, 1, value), f"type at {m.start(1)} = {value!r}"
    if kind == "mimic":
        joints = re.findall(r'<joint\b[^>]*\bname="([^"]*)"', text)
        ends = [m.end() for m in re.finditer(r"<joint\b[^>]*[^/]>", text)]
        if not joints or not ends:
            return text, "no joint to mimic"
        at = rng.choice(ends)
        multiplier, offset = rng.choice(["1", "-1", "1e200", "1e100", "0", "1e-320", "-1e151"]), rng.choice(BOUNDARY)
        mimic = f'<mimic joint="{rng.choice(joints)}" multiplier="{multiplier}" offset="{offset}"/>'
        return text[:at] + mimic + text[at:], f"mimic at {at}: {mimic}"
    data = bytearray(text.encode("utf-8", errors="surrogateescape"))  # bytes: cut, flip or insert
    at = rng.randrange(len(data) or 1)
    how = rng.choice(["cut", "flip", "insert"] if data else ["insert"])
    if how == "cut":
        data = data[:at]
    elif how == "flip":
        data[at] ^= 1 << rng.randrange(8)
    else:
        data[at:at] = rng.choice([b"<", b">", b"&", b'"', b"\x00", b"\xff", b"<!ENTITY x 'y'>", b"]]>"])
    return data.decode("utf-8", errors="surrogateescape"), f"bytes {how} at {at}"


def _configurations(robot: Robot, rng: np.random.Generator) -> np.ndarray:
    """Random configurations over the limits, and the limits themselves where they are finite."""
    q = robot.random_configuration(rng, (6,))
    lower = np.where(np.isfinite(robot.lower_limits), robot.lower_limits, robot.neutral_configuration())
    upper = np.where(np.isfinite(robot.upper_limits), robot.upper_limits, robot.neutral_configuration())
    return np.concatenate([q, lower[None], upper[None]])


def _check_one(text: str, strict: bool, rng: np.random.Generator) -> str | None:
    """None when ``text`` behaves, else what went wrong."""
    try:
        robot = Robot.from_urdf(parse_urdf_string(text, strict=strict))
    except KinetreeError:
        errors = [d for d in check_urdf_string(text, strict=strict) if d.severity == "error"]
        return None if errors else "refused, but check_urdf_string finds no error"
    errors = [d for d in check_urdf_string(text, strict=strict) if d.severity == "error"]
    if errors:
        return f"loads, but check_urdf_string finds {errors[0]}"
    if robot.nq == 0 and len(robot.link_names) == 1:
        return None
    q = _configurations(robot, rng)
    reference = robot.fk(q, method="reference")
    fast = robot.fk(q, method="fast")
    if not (np.isfinite(reference).all() and np.isfinite(fast).all()):
        return (f"non-finite poses over the limits: reference {np.isfinite(reference).all()}, "
                f"compiled {np.isfinite(fast).all()}")
    return None


@pytest.mark.parametrize("shard", range(SHARDS))
def test_every_mutation_loads_with_finite_poses_or_gives_kinetrees_error(shard):
    rng = random.Random(f"{SEED}-{shard}")
    np_rng = np.random.default_rng([SEED, shard])
    failures = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # lenient repairs warn; what matters is the result
        warnings.simplefilter("error", RuntimeWarning)  # an overflow inside FK is a failure, not a warning
        for _ in range(COUNT // SHARDS):
            name, source = rng.choice(SOURCES)
            text, what = source, []
            for _ in range(rng.choice([1, 1, 2, 3])):
                text, done = mutate(text, rng)
                what.append(done)
            strict = rng.random() < 0.5
            try:
                problem = _check_one(text, strict, np_rng)
            except Exception as e:  # noqa: BLE001 - anything but kinetree's error is what this test looks for
                problem = f"{type(e).__name__}: {e}"[:300]
            if problem is not None:
                failures.append(f"{name} ({'strict' if strict else 'lenient'}; {'; '.join(what)}): {problem}")
    assert not failures, f"seed {SEED} shard {shard}: {len(failures)} failures:\n" + "\n".join(failures[:10])
