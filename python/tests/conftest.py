# SPDX-License-Identifier: Apache-2.0
"""Shared fixtures: the bundled example data and small meshes built from it."""

from pathlib import Path

import pytest

import hairmesh

DATA = Path(__file__).resolve().parents[2] / "examples" / "data"


@pytest.fixture
def data_dir() -> Path:
    return DATA


@pytest.fixture
def scalp() -> hairmesh.HairMesh:
    """The 'scalp' group of the example head: a root layer only."""
    return hairmesh.HairMesh.from_obj(DATA / "head.obj", group="scalp")


@pytest.fixture
def short_cut() -> hairmesh.HairMesh:
    """The bundled three-layer example mesh."""
    return hairmesh.HairMesh.load(DATA / "short_cut.hmesh")
