"""The house's include rules, from the compiler's own dependency lists (g++ -MM):

- every public header (include/restitution/*.hpp) compiles on its own and reaches no file of the
  engine room (src/);
- MD (md.hpp, src/md.cpp) does not reach the modal engine it cross-checks;
- reading a chain file (chain_file.hpp) needs only the chain;
- reproduce (src/reproduce/) reaches neither the command line (src/cli/) nor generated headers;
- the engine room (src/engine/) reaches no public solver header (SOLVERS) but where ENGINE_SOLVERS
  says why: the engine that fills a solver's options and result structs, and nothing else;
- the checkpoint format's generic part (checkpoint_io) reaches no solver header at all: each
  solver writes and reads its own sections;
- the engine room reaches neither the command line (src/cli/) nor its generated headers;
- the workflows (src/run/, src/sweep/) and the Python module (python/) never reach the command
  line (src/cli/, generated/cli/): the CLI is a front end of the library, not a library;
- every public header has its test file, tests/test_<header>.cpp.

Prints the depth of each public header's include tree (the longest chain of project headers)."""
import argparse
import subprocess
import sysconfig
import sys
from pathlib import Path

MODAL = ("modal_state", "mode_sums", "fast_pass", "head.hpp", "first_return", "accurate_trig",
         "mode_blocks", "simd.hpp", "modes_engine", "hard_wall_engines")

# The public solver headers: an engine file that reaches one depends on the public layer above it.
SOLVERS = ("hard_wall.hpp", "soft_wall.hpp", "md.hpp", "collide.hpp", "thermal.hpp")
# The engine files that may reach a solver header, and why: each fills that solver's options and
# result structs (an engine's own types would only be copied into them field by field).
ENGINE_SOLVERS = {
    # the hard wall's engines return HardWallResult; hard_wall_run holds what they share
    # (resolved options, the result's scalars, the options' checkpoint section)
    "hard_wall_engines.hpp": {"hard_wall.hpp"},
    "hard_wall_run.hpp": {"hard_wall.hpp"},
    "hard_wall_run.cpp": {"hard_wall.hpp"},
    "modes_engine.cpp": {"hard_wall.hpp"},
    "convolution_engine.cpp": {"hard_wall.hpp"},
    # the soft wall's engine returns SoftWallResult and reads and writes its options' section
    "soft_wall_engine.hpp": {"soft_wall.hpp"},
    "soft_wall_engine.cpp": {"soft_wall.hpp"},
    # MD's integrators fill MdResult from MdOptions; its walls and resolved options read them
    "md_integration.hpp": {"md.hpp"},
    "md_walls.hpp": {"md.hpp"},
    "md_options.hpp": {"md.hpp"},
}
# The checkpoint format's generic part: no solver's header, directly or through another file.
CHECKPOINT_IO = ("checkpoint_io.hpp", "checkpoint_io.cpp")


def deps(compiler, source, generated, path, private=False):

    args = [compiler, "-std=c++20", "-MM", f"-I{source / 'include'}", f"-I{generated}",
            f"-I{generated / 'build'}", f"-isystem{sysconfig.get_paths()['include']}"]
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
    # The engine room below the public layer: solver headers only where ENGINE_SOLVERS says why,
    # none in the checkpoint format's generic part, never the command line or its generated headers.
    engine = src / "engine"
    public = (a.source / "include" / "restitution").resolve()
    for f in sorted(engine.glob("*.[ch]pp")):
        reached = deps(a.compiler, a.source, a.generated, f, private=True)
        solvers = {d.name for d in reached if d.parent == public and d.name in SOLVERS}
        allowed = set() if f.name in CHECKPOINT_IO else ENGINE_SOLVERS.get(f.name, set())
        for name in sorted(solvers - allowed):
            via = "the checkpoint format" if f.name in CHECKPOINT_IO else "an engine file"
            failures.append(f"src/engine/{f.name} ({via}) reaches the solver header {name}")
        for d in reached:
            if (src / "cli") in d.parents or (generated / "cli") in d.parents:
                failures.append(f"src/engine/{f.name} reaches the command line: {d}")
    # The workflows (state points and the solver table, sweeps) and the Python module are
    # clients of the library: neither reaches the command line's headers (src/cli/, generated/cli).
    for folder in ("src/run", "src/sweep", "python"):
        for f in sorted((a.source / folder).glob("*.[ch]pp")):
            for d in deps(a.compiler, a.source, a.generated, f, private=True):
                if (src / "cli") in d.parents or (generated / "cli") in d.parents:
                    failures.append(f"{folder}/{f.name} reaches the command line: {d}")
    for name in sorted(set(ENGINE_SOLVERS) - {f.name for f in engine.glob("*.[ch]pp")}):
        failures.append(f"ENGINE_SOLVERS names src/engine/{name}, which does not exist")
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
          "reproduce does not reach the command line; the engine room reaches solver headers only "
          "where it fills their structs, checkpoint_io none, and never the command line; the workflows "
          "and Python do not reach the command line")


main()
