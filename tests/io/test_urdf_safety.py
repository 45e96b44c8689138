"""Hostile XML: entity expansion bombs, external entities, oversized files. Each must fail fast and clearly."""

from __future__ import annotations

import time

import pytest

from kinetree import URDFError
from kinetree.io.urdf import check_urdf, check_urdf_string, parse_urdf_string, read_urdf
from tests.io._urdf_helpers import END, ROBOT, doc


def billion_laughs(levels: int = 10) -> str:
    entities = ['  <!ENTITY lol0 "lol">']
    entities += [f'  <!ENTITY lol{i} "{f"&lol{i - 1};" * 10}">' for i in range(1, levels)]
    return doc('<?xml version="1.0"?>', "<!DOCTYPE robot [", *entities, "]>",
               f'<robot name="&lol{levels - 1};">', f'<link name="a">&lol{levels - 1};</link>', END)


@pytest.mark.parametrize("levels", [3, 10])
def test_billion_laughs_fails_fast_without_expanding(levels):
    text = billion_laughs(levels)
    start = time.perf_counter()
    with pytest.raises(URDFError) as info:
        parse_urdf_string(text)
    assert time.perf_counter() - start < 1.0
    assert "entity declarations are not allowed" in str(info.value)
    assert info.value.diagnostics[0].line == 3  # the first <!ENTITY
    assert all(len(d.message) < 500 for d in info.value.diagnostics)  # nothing expanded into a message


def test_billion_laughs_file(tmp_path):
    path = tmp_path / "lol.urdf"
    path.write_text(billion_laughs())
    diagnostics = check_urdf(path)
    assert diagnostics[0].severity == "error" and "entity declarations" in diagnostics[0].message
    with pytest.raises(URDFError):
        read_urdf(path, strict=False)


@pytest.fixture
def secret(tmp_path):
    path = tmp_path / "secret.txt"
    path.write_text("TOP-SECRET-CONTENT")
    return path


@pytest.mark.parametrize("where", ["attribute", "text", "extra"])
def test_external_entity_is_rejected_and_not_read(secret, where):
    use = {"attribute": ('<robot name="&x;">', '<link name="a"/>'),
           "text": (ROBOT, '<link name="a">&x;</link>'),
           "extra": (ROBOT, '<link name="a"/><gazebo>&x;</gazebo>')}[where]
    text = doc('<?xml version="1.0"?>', f'<!DOCTYPE robot [<!ENTITY x SYSTEM "file://{secret}">]>', *use, END)
    with pytest.raises(URDFError) as info:
        parse_urdf_string(text, strict=False)
    assert "entity declarations are not allowed" in str(info.value)
    for d in info.value.diagnostics:
        assert "TOP-SECRET" not in d.message
    assert info.value.diagnostics[0].line == 2


def test_external_etc_passwd_entity_is_not_leaked():
    text = doc('<?xml version="1.0"?>', '<!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]>',
               '<robot name="&x;"><link name="a"/></robot>')
    diagnostics = check_urdf_string(text)
    assert diagnostics and diagnostics[0].message.startswith("entity declarations are not allowed")
    assert not any("root:" in d.message for d in diagnostics)


def test_unused_entity_declaration_is_rejected():
    text = doc('<?xml version="1.0"?>', '<!DOCTYPE robot [<!ENTITY unused "u">]>', ROBOT, '<link name="a"/>', END)
    (d,) = check_urdf_string(text)
    assert d.line == 2 and "entity declarations" in d.message


def test_parameter_entity_is_rejected():
    text = doc('<?xml version="1.0"?>', '<!DOCTYPE robot [<!ENTITY % p "x">]>', ROBOT, '<link name="a"/>', END)
    assert "entity declarations" in check_urdf_string(text)[0].message


def test_doctype_without_entities_is_accepted_and_not_fetched():
    text = doc('<?xml version="1.0"?>', '<!DOCTYPE robot SYSTEM "http://example.invalid/robot.dtd">', ROBOT,
               '<link name="a"/>', END)
    start = time.perf_counter()
    assert parse_urdf_string(text).links[0].name == "a"
    assert time.perf_counter() - start < 1.0


def test_oversized_file_is_refused_before_parsing(tmp_path):
    path = tmp_path / "big.urdf"
    path.write_bytes(b"<robot" + b" " * 2000)  # not even XML: it must not be parsed
    with pytest.raises(URDFError) as info:
        read_urdf(path, max_bytes=1000)
    (d,) = info.value.diagnostics
    assert d.line == 0 and "2006 bytes" in d.message and "max_bytes=1000" in d.message
    assert check_urdf(path, max_bytes=1000) == (d,)
    assert "XML syntax error" in check_urdf(path)[0].message  # under the default limit it is parsed


def test_oversized_string_is_refused():
    text = doc(ROBOT, '<link name="a"/>', END)
    with pytest.raises(URDFError, match="max_bytes=10"):
        parse_urdf_string(text, max_bytes=10)
    assert parse_urdf_string(text, max_bytes=len(text)).name == "r"


def test_entity_text_in_a_comment_is_not_a_declaration():
    """``<!ENTITY`` inside a comment (with or without a DOCTYPE) is text, not a declaration (issue
    "Reliability", item 3); a real one, also after a comment inside the DTD, is still refused at its line."""
    from kinetree.io.urdf import check_urdf_string

    with_doctype = ('<?xml version="1.0"?>\n<!DOCTYPE robot>\n<!-- see <!ENTITY x "y"> -->\n'
                    '<robot name="a"><link name="b"/></robot>')
    assert check_urdf_string(with_doctype) == ()
    broken = '<?xml version="1.0"?>\n<!-- <!ENTITY -->\n<robot name="a"><link name="b"></robot>'
    (d,) = check_urdf_string(broken)
    assert "XML syntax error" in d.message
    for text in ('<?xml version="1.0"?>\n<!DOCTYPE robot [\n<!ENTITY x "y">\n]>\n<robot name="a"><link name="&x;"/></robot>',
                 '<?xml version="1.0"?>\n<!DOCTYPE robot [\n<!-- c --><!ENTITY x "y">\n]>\n<robot name="a"/>'):
        (d,) = [x for x in check_urdf_string(text) if "entity" in x.message]
        assert d.line == 3
