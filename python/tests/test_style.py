# SPDX-License-Identifier: Apache-2.0
"""Styling through Python: styles from dicts, JSON and files; measured effects."""

import json

import numpy as np
import pytest

import hairmesh


def arc_lengths(strands):
    pts = strands.points.astype(np.float64)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    off = strands.offsets
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    return cum[off[1:] - 1] - cum[off[:-1]]


def test_style_sources_agree(tmp_path, short_cut):
    spec = {"seed": 3, "operations": [{"type": "curl", "radius": 0.2, "frequency": 1.5},
                                      {"type": "frizz", "amplitude": 0.02}]}
    path = tmp_path / "curly.json"
    path.write_text(json.dumps(spec))
    styles = [hairmesh.Style(spec), hairmesh.Style(json.dumps(spec)), hairmesh.Style.load(path),
              hairmesh.Style(path), hairmesh.Style.from_json(json.dumps(spec))]
    assert styles[0].kind == "style" and styles[0].operations == ["curl", "frizz"] and styles[0].seed == 3
    results = [short_cut.grow(count=400, seed=5, style=s).points.copy() for s in styles]
    results.append(short_cut.grow(count=400, seed=5, style=spec).points.copy())
    for r in results[1:]:
        np.testing.assert_array_equal(r, results[0])
    plain = short_cut.grow(count=400, seed=5)
    assert not np.array_equal(plain.points, results[0])
    # apply_style on unstyled strands gives what styled growth gives.
    plain.apply_style(short_cut, spec)
    np.testing.assert_array_equal(plain.points, results[0])


def test_length_cut_is_measured_on_the_output(short_cut):
    plain = short_cut.grow(count=300, seed=2, samples_per_segment=8)
    cut = short_cut.grow(count=300, seed=2, samples_per_segment=8,
                         style={"operations": [{"type": "length", "fraction": 0.6}]})
    np.testing.assert_allclose(arc_lengths(cut), 0.6 * arc_lengths(plain), rtol=1e-4)
    assert cut.point_count < plain.point_count


def test_length_detaches_point_views(short_cut):
    strands = short_cut.grow(count=200, seed=1)
    pts = strands.points
    before = pts.copy()
    strands.apply_style(short_cut, {"operations": [{"type": "length", "fraction": 0.5}]})
    assert not pts.flags.writeable  # the layout changed: the old view is a read-only snapshot
    np.testing.assert_array_equal(pts, before)
    assert strands.points.shape[0] < before.shape[0]


def test_groups(short_cut):
    groups = {"groups": [{"id": 0, "count": 300, "seed": 1},
                         {"id": 7, "count": 100, "seed": 2,
                          "style": {"operations": [{"type": "frizz", "amplitude": 0.3}]}}]}
    style = hairmesh.Style(groups)
    assert style.kind == "groups" and style.group_ids == [0, 7]
    strands = short_cut.grow(style=style)
    ids = strands.group_ids
    assert strands.strand_count == 400 and (ids == 0).sum() == 300 and (ids == 7).sum() == 100


def test_style_errors(short_cut, tmp_path):
    with pytest.raises(hairmesh.ParseError, match=r"<string>:1:\d+: \"radius\" must be"):
        hairmesh.Style('{"operations": [{"type": "curl", "radius": -1}]}')
    with pytest.raises(hairmesh.ParseError, match="unknown key"):
        hairmesh.Style({"operations": [{"type": "curl", "amplitude": 1}]})
    with pytest.raises(hairmesh.IoError):
        hairmesh.Style.load(tmp_path / "missing.json")
    with pytest.raises(TypeError):
        short_cut.grow(count=10, style=42)
    path = tmp_path / "a.hair"
    short_cut.grow(count=50, seed=1).save(path)
    read = hairmesh.Strands.load(path)
    before = read.points.copy()
    with pytest.raises(hairmesh.InvalidArgumentError, match="embedding"):
        read.apply_style(short_cut, {"operations": [{"type": "curl"}]})
    np.testing.assert_array_equal(read.points, before)


def test_wisps_document_grows_members(short_cut):
    doc = {"wisps": {"count": 20, "seed": 3, "strandsPerWisp": 10, "radius": 0.3}}
    style = hairmesh.Style(doc)
    assert style.kind == "wisps"
    members = short_cut.grow(style=style)
    assert members.strand_count == 200
    again = short_cut.grow(style=doc)
    np.testing.assert_array_equal(members.points, again.points)  # deterministic for the seed


def test_style_operations_table():
    table = hairmesh.style_operations()
    names = [op["name"] for op in table]
    assert names[:8] == ["curl", "wave", "frizz", "noise", "clump", "length", "twist", "strays"]
    assert names[0] in hairmesh.Style.__doc__ and names[-1] in hairmesh.Style.__doc__
    for op in table:
        assert list(op["fields"])[0] == "amount"
        # Every field of the table is a key the reader takes, at both ends of its range.
        for key, f in op["fields"].items():
            assert f["min"] <= f["default"] <= f["max"]
            for v in (f["min"], f["max"]):
                value = int(v) if f["integer"] else v
                style = hairmesh.Style({"operations": [{"type": op["name"], key: value}]})
                assert style.operations == [op["name"]]
        with pytest.raises(hairmesh.ParseError, match="unknown key"):
            hairmesh.Style({"operations": [{"type": op["name"], "nonsense": 1}]})
    length = table[names.index("length")]
    assert length["cuts"] and not length["needs_frame"]
    assert table[names.index("curl")]["default_ramp"] == [(0.0, 0.0), (0.1, 1.0)]
