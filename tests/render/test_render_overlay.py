"""The viewer overlay's cascade line says how many of the service's cascades are drawn, and which."""

import json
import shutil
import subprocess
from pathlib import Path

UI = Path(__file__).resolve().parents[2] / "clients" / "web" / "js" / "ui.js"
CASES = {"[0], 1": "cascades 1 of 1 drawn: #0", "[], 1": "cascades 0 of 1 drawn",
         "[0, 1], 3": "cascades 2 of 3 drawn: #0 #1"}


def test_the_cascade_line_counts_the_cascades_drawn():
    node = shutil.which("node")
    assert node, "node (>= 18) is needed to run the viewer's modules"
    calls = ", ".join(f"cascadeLine({args})" for args in CASES)
    script = f"import {{ cascadeLine }} from {json.dumps(UI.as_uri())}; console.log(JSON.stringify([{calls}]));"
    out = subprocess.run([node, "--input-type=module", "-e", script], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout) == list(CASES.values())
