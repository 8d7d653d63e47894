"""The house's include rules, from the compiler's own dependency lists (g++ -MM):

- every public header (include/restitution/*.hpp) compiles on its own and reaches no file of the
  engine room (src/);
- MD (md.hpp, src/md.cpp) does not reach the modal engine it cross-checks;
- reading a chain file (chain_file.hpp) needs only the chain;
- reproduce (src/reproduce/) reaches neither the command line (src/cli/) nor generated headers;
- every public header has its test file, tests/test_<header>.cpp.

Prints the depth of each public header's include tree (the longest chain of project headers)."""
import argparse
import subprocess
import sys
from pathlib import Path

MODAL = ("modal_state", "mode_sums", "fast_pass", "head.hpp", "first_return", "accurate_trig",
         "mode_blocks", "simd.hpp", "modes_engine", "hard_wall_engines")


def deps(compiler, source, generated, path, private=False):
    args = [compiler, "-std=c++20", "-MM", f"-I{source / 'include'}", f"-I{generated}"]
    if private:
        args.append(f"-I{source / 'src'}")
    r = subprocess.run(args + [str(path)], capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{path}: does not compile on its own:\n{r.stderr}")
    text = r.stdout.replace("\\\n", " ")
    files = text.split(":", 1)[1].split()
    return [Path(f).resolve() for f in files[1:]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--compiler", required=True)
    ap.add_argument("--source", type=Path, required=True)
    ap.add_argument("--generated", type=Path, required=True)
    a = ap.parse_args()
    src = (a.source / "src").resolve()
    root = a.source.resolve()
    failures = []
    depth = {}
    headers = sorted((a.source / "include" / "restitution").glob("*.hpp"))
    own = {}
    for h in headers:
        d = deps(a.compiler, a.source, a.generated, h)
        own[h.resolve()] = [f for f in d if root in f.parents]
        for f in d:
            if src in f.parents:
                failures.append(f"{h.name} reaches the engine room: {f}")
        syntax = subprocess.run([a.compiler, "-std=c++20", "-fsyntax-only", "-x", "c++",
                                 f"-I{a.source / 'include'}", f"-I{a.generated}", str(h)],
                                capture_output=True, text=True)
        if syntax.returncode != 0:
            failures.append(f"{h.name} does not compile on its own: {syntax.stderr[:400]}")

    def tree_depth(h, seen=()):
        if h in seen:
            return 0
        direct = [f for f in own.get(h, []) if f.suffix == ".hpp" and f != h]
        # own[] holds the transitive closure; a header's depth is 1 + the deepest header it lists
        return 1 + max((tree_depth(f, seen + (h,)) for f in direct if f in own), default=0)

    for h in headers:
        depth[h.name] = tree_depth(h.resolve())
    for name in ("md.hpp", "chain_file.hpp"):
        for f in own[(a.source / "include" / "restitution" / name).resolve()]:
            if any(m in f.name for m in MODAL):
                failures.append(f"{name} reaches the modal engine: {f}")
    for f in deps(a.compiler, a.source, a.generated, a.source / "src" / "md.cpp", private=True):
        if any(m in f.name for m in MODAL):
            failures.append(f"src/md.cpp reaches the modal engine: {f}")
    chain_file = own[(a.source / "include" / "restitution" / "chain_file.hpp").resolve()]
    extra = [f.name for f in chain_file if f.name not in ("chain_file.hpp", "chain.hpp")]
    if extra:
        failures.append(f"chain_file.hpp needs more than the chain: {extra}")
    # reproduce is a library module: the CLI hands it its paths (ReproduceSettings), so no file
    # of src/reproduce/ reaches the command line's headers or the generated ones.
    generated = a.generated.resolve()
    for f in sorted((a.source / "src" / "reproduce").glob("*.cpp")):
        for d in deps(a.compiler, a.source, a.generated, f, private=True):
            if (src / "cli") in d.parents or generated in d.parents:
                failures.append(f"src/reproduce/{f.name} reaches the command line: {d}")
    for h in headers:
        if not (a.source / "tests" / f"test_{h.stem}.cpp").exists():
            failures.append(f"{h.name} has no tests/test_{h.stem}.cpp")
    print("include depth of the public headers (project headers on the longest chain):")
    for name, d in sorted(depth.items(), key=lambda kv: -kv[1]):
        print(f"  {d}  {name}")
    if failures:
        print("\n".join(failures), file=sys.stderr)
        sys.exit(1)
    print("ok: no public header reaches src/; MD and chain files do not reach the modal engine; "
          "reproduce does not reach the command line")


main()
