"""The README's Python example runs as written."""

import re


def test_the_readme_python_example_runs(source_dir, tmp_path, monkeypatch, capsys):
    readme = (source_dir / "README.md").read_text()
    section = readme.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 1
    monkeypatch.chdir(tmp_path)
    exec(compile(blocks[0], "README.md", "exec"), {})
    fell, steps = capsys.readouterr().out.splitlines()[0].split()
    assert fell in ("True", "False") and int(steps) > 0
