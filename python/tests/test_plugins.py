# SPDX-License-Identifier: Apache-2.0
"""The exporter registry: built-ins and plugins, errors with the library's messages."""

import numpy as np
import pytest

import hairmesh


def test_registry_lists_builtins():
    ids = {p["id"]: p for p in hairmesh.plugins()}
    assert ids["hair"]["built_in"] and ".hair" in ids["hair"]["extensions"]
    assert ids["hmesh"]["built_in"] and ids["hmesh"]["needs_mesh"]


def test_export_by_extension_and_id(tmp_path, short_cut):
    strands = short_cut.grow(count=100, seed=1)
    strands.export(tmp_path / "a.hair")
    strands.export(tmp_path / "b.bin", plugin="hair")
    assert (tmp_path / "a.hair").read_bytes() == (tmp_path / "b.bin").read_bytes()
    np.testing.assert_array_equal(hairmesh.Strands.load(tmp_path / "b.bin").points, strands.points)
    short_cut.export(tmp_path / "m.hmesh")
    assert hairmesh.HairMesh.load(tmp_path / "m.hmesh") == short_cut


def test_export_errors(tmp_path, short_cut):
    strands = short_cut.grow(count=10, seed=1)
    with pytest.raises(hairmesh.InvalidArgumentError, match="no exporter handles"):
        strands.export(tmp_path / "x.xyz")
    with pytest.raises(hairmesh.InvalidArgumentError, match="no exporter with id"):
        strands.export(tmp_path / "x.pov", plugin="nosuch")
    with pytest.raises(hairmesh.IoError):
        hairmesh.load_plugin(tmp_path / "missing.so")
    if any(p["id"] == "povray" for p in hairmesh.plugins()):
        with pytest.raises(hairmesh.Error, match="unknown option 'bogus'"):
            strands.export(tmp_path / "x.pov", options={"bogus": 1})
        assert not (tmp_path / "x.pov").exists()


def test_povray_plugin_is_installed_with_the_package():
    povray = [p for p in hairmesh.plugins() if p["id"] == "povray"]
    assert povray, hairmesh.plugin_rejections()
    assert povray[0]["path"].startswith(hairmesh.plugin_folder())
