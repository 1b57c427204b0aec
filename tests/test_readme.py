"""The README's Python API example runs as printed (on a short end time)."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_python_api_example_runs(tmp_path, capsys, monkeypatch):
    text = README.read_text()
    section = text[text.index("### Python API"):]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert 'apply_overrides(case.load("demo"), ["wave.height_ratio=0.15"])' in code
    code = code.replace('["wave.height_ratio=0.15"]', '["wave.height_ratio=0.15", "time.end_time=0.03"]')
    monkeypatch.chdir(tmp_path)
    exec(compile(code, str(README), "exec"), {})
    printed = capsys.readouterr().out
    assert "t = 0.0" in printed  # the callback ran at the samples
    assert (tmp_path / "runs" / "mine" / "summary.json").exists()
