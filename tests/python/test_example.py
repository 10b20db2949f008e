"""examples/python/table1_mu.py runs at tiny n and writes its figure."""
import os
import pathlib
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python" / "table1_mu.py"


def test_table1_example_writes_its_png(tmp_path):
    png = tmp_path / "mu.png"
    out = subprocess.run([sys.executable, str(EXAMPLE), "40", str(png)], check=True,
                         capture_output=True, text=True, env=dict(os.environ))
    assert out.stdout.count("mu ") == 3, out.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
