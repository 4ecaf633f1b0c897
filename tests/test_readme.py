"""The README's Python example runs, and its three solvers agree where they must."""

import re
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def test_readme_python_example_runs(capsys):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "README has a Python example"
    namespace = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    lag, eul, agar = namespace["lag"], namespace["eul"], namespace["agar"]
    for ds in (lag, eul, agar):
        assert ds.attrs["wall_time_s"] > 0 and list(ds["tau"].values) == [0.0, 0.5, 1.0]
    # the coarse Eulerian grid of the example is within 3 % of the reference at tau = 1
    assert abs(float(eul.r_b[-1]) / float(lag.r_b[-1]) - 1) < 0.03
