# SPDX-License-Identifier: Apache-2.0
"""The example script runs as it is and writes what it says."""

import subprocess
import sys
from pathlib import Path

import hairmesh

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "python_workflow.py"


def test_example_runs_as_is(tmp_path):
    run = subprocess.run([sys.executable, str(EXAMPLE), str(tmp_path / "out")], capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert "wrote" in run.stdout
    strands = hairmesh.Strands.load(tmp_path / "out" / "groom.hair")
    assert strands.strand_count == 10_000
    mesh = hairmesh.HairMesh.load(tmp_path / "out" / "groom.hmesh")
    assert mesh.layer_count == 6 and mesh.validate() == []
