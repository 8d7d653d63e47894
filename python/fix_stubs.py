"""Makes stubgen's restitution/_core.pyi valid Python: a result field named `lambda` (the paper's
lambda) cannot be written as an attribute in a stub, so it is left out there (it is reached as
`r.lambda_` or `getattr(r, "lambda")`); the module's __version__, which stubgen omits; and the
types of the sweep's arguments, which the binding takes as Python objects (a dict or a path, a
callable or None).

Usage: fix_stubs.py PATH.pyi
"""
import keyword
import re
import sys

path = sys.argv[1]
lines = open(path).read().splitlines()
out = []
for line in lines:
    m = re.match(r"\s*def (\w+)\(", line)
    if m and keyword.iskeyword(m.group(1)):
        if out and out[-1].strip() == "@property":
            out.pop()
        continue
    if line.startswith("def sweep("):
        line = ("def sweep(spec: dict[str, Any] | str | os.PathLike[str], "
                "store: str | os.PathLike[str], workers: int | None = ..., "
                "retry_failed: bool = ..., "
                "progress: Callable[[int, int, int], object] | None = ...) -> Store: ...")
    if line.strip() == "def __init__(self, path: object) -> None: ...":
        line = line.replace("path: object", "path: str | os.PathLike[str]")
    if "__hash__: ClassVar[None]" in line:  # unhashable by design, as typeshed writes it
        line += "  # type: ignore[assignment]"
    out.append(line)
# The names the sweep's types use.
out.insert(0, "import os")
out.insert(1, "from typing import Any, Callable")
# Module attributes stubgen leaves out (dunders).
out.append("")
out.append("__version__: str")
open(path, "w").write("\n".join(out) + "\n")
