"""The Python examples of the README and docs/python.md run as printed, from the repository
root (they name the shipped files by relative paths)."""

import contextlib
import io
import re

import pytest

from conftest import REPO

DOCS = {"README.md": "## Python", "docs/python.md": "## A first example"}


def first_python_block(path, heading):
    """The first ```python block after `heading` in the Markdown file `path`."""
    text = (REPO / path).read_text()
    after = text[text.index(heading):]
    return re.search(r"```python\n(.*?)```", after, re.S).group(1)


@pytest.mark.parametrize("path", DOCS)
def test_documented_example_runs(path, monkeypatch):
    code = first_python_block(path, DOCS[path])
    monkeypatch.chdir(REPO)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, f"{path} example", "exec"), {})
    assert out.getvalue().strip(), "the example prints its results"
    assert "nan" not in out.getvalue().lower()
