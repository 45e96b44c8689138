"""``write_urdf`` on every URDF of example-robot-data: read -> write -> read is the identity, bit for bit.

Files strict mode reads are round-tripped in strict mode, the others in lenient mode; the one file neither
mode reads (an empty ``<robot>``) is named here. Besides the data, the written text must be a fixed point
and every unknown element (``Extra``) must come back verbatim, at the same level, in the same order.
"""

from __future__ import annotations

import dataclasses
import functools
from collections import Counter

import pytest
from lxml import etree

from kinetree import URDFError
from kinetree.io.urdf import UrdfRobot, parse_urdf_string, read_urdf, urdf_to_string, write_urdf
from tests.conftest import CORPUS, corpus_id
from tests.io._urdf_helpers import bits

#: Neither mode reads these (see test_urdf_corpus.py); every other file must round-trip.
UNREADABLE = {"ur_description/urdf/ur3.urdf"}
ROBOTS = {corpus_id(path): path for path in CORPUS}
SAFE = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, remove_comments=False)


def data(robot: UrdfRobot) -> tuple:
    """The description itself: not the file name nor the diagnostics (their lines move when rewritten)."""
    return bits(dataclasses.replace(robot, file="", diagnostics=()))


def c14n(xml: str) -> bytes:
    return etree.tostring(etree.fromstring(xml.encode("utf-8"), SAFE), method="c14n")


def all_extras(robot: UrdfRobot) -> list[tuple[str, str, str, bytes]]:
    """Every extra with where it belongs: (owner, tag, xml, canonical xml)."""
    found = [("robot", e.tag, e.xml, c14n(e.xml)) for e in robot.extras]
    for link in robot.links:
        found += [(f"link {link.name}", e.tag, e.xml, c14n(e.xml)) for e in link.extras]
    for joint in robot.joints:
        found += [(f"joint {joint.name}", e.tag, e.xml, c14n(e.xml)) for e in joint.extras]
    return found


def read_either(cid: str) -> tuple[UrdfRobot, bool] | None:
    """The file read strictly if it can be, else leniently; None only for the files named UNREADABLE."""
    for strict in (True, False):
        try:
            return read_urdf(ROBOTS[cid], strict=strict), strict
        except URDFError:
            continue
    assert cid in UNREADABLE, f"{cid} cannot be read in either mode"
    return None


@functools.cache
def round_trip(cid: str) -> tuple[UrdfRobot, bool, str, UrdfRobot] | None:
    """(robot as read, strict, its written text, that text read again), once per file for every test."""
    got = read_either(cid)
    if got is None:
        return None
    robot, strict = got
    text = urdf_to_string(robot)
    return robot, strict, text, parse_urdf_string(text, strict=strict)


def raw_robot_extras(root) -> list[str]:
    """Tags of the <robot> children that are not link/joint/material, straight from the XML."""
    return [etree.QName(e).localname for e in root.iterchildren(etree.Element)
            if e.tag not in ("link", "joint", "material")]


def test_the_corpus_is_round_tripped(corpus):
    readable = [cid for cid in ROBOTS if cid not in UNREADABLE]
    assert len(readable) >= 60 and set(ROBOTS) >= UNREADABLE


@pytest.mark.parametrize("cid", sorted(ROBOTS))
def test_read_write_read_is_the_identity(cid):
    got = round_trip(cid)
    if got is None:
        return
    robot, strict, text, again = got
    assert data(again) == data(robot)
    assert again == dataclasses.replace(robot, file="<string>", diagnostics=again.diagnostics)
    assert urdf_to_string(again) == text  # a fixed point
    assert all(d.severity == "warning" for d in again.diagnostics)
    if strict:  # the same findings (their lines move); lenient repairs are written out, so not for those
        assert Counter(d.message for d in again.diagnostics) == Counter(d.message for d in robot.diagnostics)


@pytest.mark.parametrize("cid", sorted(ROBOTS))
def test_extras_survive_verbatim(cid):
    got = round_trip(cid)
    if got is None:
        return
    robot, _, text, again = got
    before, after = all_extras(robot), all_extras(again)
    assert [(owner, tag, canon) for owner, tag, _, canon in after] == [
        (owner, tag, canon) for owner, tag, _, canon in before]
    assert [x for _, _, x, _ in after] == [x for _, _, x, _ in before]  # even the serialised text
    # independently of the reader: the written <robot> has the source's robot-level extras, in order
    source_root = etree.parse(str(ROBOTS[cid]), SAFE).getroot()
    written_root = etree.fromstring(text.encode("utf-8"), SAFE)
    assert raw_robot_extras(written_root) == raw_robot_extras(source_root)


def test_the_corpus_has_extras_at_every_level_that_has_them_in_urdf(corpus):
    counts = Counter()
    for cid in ROBOTS:
        got = round_trip(cid)
        if got is not None:
            counts.update(owner.split()[0] for owner, *_ in all_extras(got[0]))
    assert counts["robot"] > 1000 and counts["link"] > 100  # gazebo/transmission; contact, material, ...


@pytest.mark.parametrize("cid", ["talos_data/robots/talos_full_v2.urdf", "panda_description/urdf/panda.urdf",
                                 "alex_description/urdf/alex_psyonic_hands.urdf"])
def test_written_files_read_back_equal(cid, tmp_path):
    robot, strict = read_either(cid)
    path = tmp_path / "out.urdf"
    text = write_urdf(robot, path)
    assert path.read_bytes() == text.encode("utf-8")
    again = read_urdf(path, strict=strict)
    assert again.file == str(path)
    assert data(again) == data(robot)
