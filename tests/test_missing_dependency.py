"""One way to report a missing optional package: ``MissingDependencyError``, naming the extra to install."""

from __future__ import annotations

import pickle
import sys

import pytest

import kinetree
from kinetree import KinetreeError, MissingDependencyError
from tests.cli._helpers import run


def hide(monkeypatch, *packages: str) -> None:
    """Make ``import package`` (and its submodules, even those already imported) raise ImportError."""
    for name in list(sys.modules):
        if any(name == p or name.startswith(p + ".") for p in packages):
            monkeypatch.setitem(sys.modules, name, None)
    for p in packages:
        monkeypatch.setitem(sys.modules, p, None)


def python_3_10(monkeypatch) -> None:
    """Take the Python 3.10 branch (tomli instead of tomllib), with tomli not installed."""
    monkeypatch.setattr(sys, "version_info", (3, 10, 0, "final", 0))
    hide(monkeypatch, "tomli")


def test_the_message_names_the_feature_the_package_and_the_extra():
    e = MissingDependencyError("kinetree render", "matplotlib", extra="plot")
    assert str(e) == 'kinetree render needs matplotlib: pip install "kinetree[plot]"'
    assert (e.feature, e.package, e.packages, e.extra) == ("kinetree render", "matplotlib", ("matplotlib",), "plot")
    assert isinstance(e, KinetreeError) and isinstance(e, ImportError) and e.name == "matplotlib"


def test_several_packages_and_a_plain_dependency():
    e = MissingDependencyError("the browser viewer", ("viser", "trimesh"), extra="view")
    assert str(e) == 'the browser viewer needs viser and trimesh: pip install "kinetree[view]"'
    assert e.package == "viser and trimesh" and e.packages == ("viser", "trimesh")
    e = MissingDependencyError("reading TOML on Python 3.10", "tomli", extra=None)
    assert str(e) == "reading TOML on Python 3.10 needs tomli: pip install tomli"


def test_it_survives_pickling():  # a Dask worker sends its errors back pickled
    e = pickle.loads(pickle.dumps(MissingDependencyError("Sobol sampling", "scipy", extra="workspace")))
    assert str(e) == 'Sobol sampling needs scipy: pip install "kinetree[workspace]"' and e.extra == "workspace"


def test_require_names_the_top_level_package(monkeypatch):
    from kinetree._errors import require

    hide(monkeypatch, "scipy")
    with pytest.raises(MissingDependencyError, match=r'^x needs scipy: pip install "kinetree\[workspace\]"$'):
        require("x", "scipy.stats.qmc", extra="workspace")
    assert require("x", "json", extra=None).__name__ == "json"


def _robot():
    return kinetree.load("urdf_exercise")


def _xacro(tmp_path):
    path = tmp_path / "r.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="a"/></robot>')
    return kinetree.load(path)


def _dh_table(tmp_path):
    path = tmp_path / "t.toml"
    path.write_text('convention = "standard"\n[[joint]]\ntype = "R"\na = 1.0\nalpha = 0.0\nd = 0.0\n')
    return kinetree.load(path)


def _mechanism(tmp_path):
    from kinetree.mobility import Mechanism

    path = tmp_path / "m.toml"
    path.write_text('space = "planar"\nground = "g"\n[[joint]]\ntype = "R"\nbetween = ["g", "a"]\n')
    return Mechanism.from_toml(path)


def _render(tmp_path):
    from kinetree.viz import render

    return render(_robot(), tmp_path / "r.png")


def _viewer(tmp_path):
    from kinetree.viewer import Viewer

    return Viewer(_robot(), port=0)


def _drawing(tmp_path):
    from kinetree.viz import draw_robot

    return draw_robot(_robot())


def _sobol(tmp_path):
    from kinetree.spaces import ConfigurationSampler

    return ConfigurationSampler(_robot(), method="sobol").unit(0, 8)


def _dask(tmp_path):
    from kinetree.spaces import dask_client

    with dask_client(workers=1):
        pass


SITES = {  # what needs a package, the package hidden, the message expected
    "xacro": (_xacro, ("xacro",), r'r\.urdf\.xacro: reading \.xacro files needs xacro: pip install "kinetree\[xacro\]"'),
    "dh-toml": (_dh_table, "3.10", r"t\.toml: reading TOML on Python 3\.10 needs tomli: pip install tomli"),
    "mechanism-toml": (_mechanism, "3.10", r"^reading TOML on Python 3\.10 needs tomli: pip install tomli$"),
    "render": (_render, ("matplotlib", "mpl_toolkits"),
               r'^drawing a picture needs matplotlib: pip install "kinetree\[plot\]"$'),
    "viewer": (_viewer, ("viser",), r'^the browser viewer needs viser and trimesh: pip install "kinetree\[view\]"$'),
    "viz": (_drawing, ("matplotlib",), r'^drawing a picture needs matplotlib: pip install "kinetree\[plot\]"$'),
    "sobol": (_sobol, ("scipy",), r'^sobol sampling needs scipy: pip install "kinetree\[workspace\]"$'),
    "dask": (_dask, ("distributed",), r'^running on Dask needs distributed: pip install "kinetree\[dask\]"$'),
}


@pytest.mark.parametrize("site", SITES)
def test_each_site_raises_it_when_its_package_is_missing(site, tmp_path, monkeypatch):
    make, hidden, message = SITES[site]
    if hidden == "3.10":
        python_3_10(monkeypatch)
    else:
        hide(monkeypatch, *hidden)
    with pytest.raises(MissingDependencyError, match=message):
        make(tmp_path)


def test_the_progress_bar_without_rich(monkeypatch):
    import io

    from kinetree.spaces._progress import ProgressBar

    hide(monkeypatch, "rich")
    bar = ProgressBar(10, "samples", stream=io.StringIO(), delay=0.0, enabled=True)
    with pytest.raises(MissingDependencyError, match=r'^the progress bar needs rich: pip install "kinetree\[workspace\]"$'):
        bar.advance(1)


@pytest.mark.parametrize("argv", [("render", "urdf_exercise", "-o", "r.png"), ("plot", "planar_3r", "-o", "r.png")])
def test_the_cli_prints_one_line_and_no_traceback(argv, capsys, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    hide(monkeypatch, "matplotlib")
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert err == 'kinetree: error: drawing a picture needs matplotlib: pip install "kinetree[plot]"\n'
