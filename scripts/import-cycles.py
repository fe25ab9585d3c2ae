#!/usr/bin/env python3
"""Import cycles between the modules of each crate of the workspace.

usage: import-cycles.py [CRATE_DIR ...]   (default: every crate of the workspace)
A module is a file under src/ (`a/mod.rs` is module `a`); module M imports N when M's code (not
its comments) names a path into N: `crate::N…`, `super::…` (resolved to the deepest module the
path names, a sibling or the parent) or, in a `mod.rs`/`lib.rs`, `use child::…` (a `pub use`
there is the module's front, a re-export, and the crate root is a front as a whole). The import graph's strongly connected components with more
than one module are the cycles; each is printed with its modules, and the exit status is 1 when
any crate has one. Only `crate::`, `super::` and child-`use` paths are read: a path written
through a re-export counts as an import of the module that holds the re-export.
"""
import pathlib
import re
import sys

CRATES = ["sim", "sim/mujoco-sys", "controller", "detector", "trial", "study", "report", "experiments", "play", "cli"]


def strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return "\n".join(line.split("//")[0] for line in text.splitlines())


def module_of(src: pathlib.Path, path: pathlib.Path) -> str:
    rel = path.relative_to(src).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "mod":
        parts = parts[:-1]
    if parts in (["lib"], ["main"]):
        return "crate"
    return "::".join(parts)


def paths_after(text: str, prefix: str) -> list[list[str]]:
    """The path segments after each `prefix::` (both `prefix::a::b` and `prefix::{a::b, c}`)."""
    out = []
    for m in re.finditer(re.escape(prefix) + r"::((?:[A-Za-z_][A-Za-z0-9_]*::)*)(\{[^}]*\}|[A-Za-z_][A-Za-z0-9_]*)", text):
        head = [seg for seg in m.group(1).split("::") if seg]
        tail = m.group(2)
        if tail.startswith("{"):
            for item in tail[1:-1].split(","):
                item = item.strip()
                if item:
                    out.append(head + [seg for seg in re.split(r"::", item.split(" ")[0]) if seg])
        else:
            out.append(head + [tail])
    return out


def resolve(base: list[str], segments: list[str], modules: dict) -> str:
    """The deepest module named by base + segments (its items count as the module)."""
    best = "::".join(base) if base else "crate"
    for i in range(1, len(segments) + 1):
        name = "::".join(base + segments[:i])
        if name in modules:
            best = name
        else:
            break
    return best


def graph(crate_dir: pathlib.Path) -> dict[str, set[str]]:
    src = crate_dir / "src"
    files = [p for p in src.rglob("*.rs") if p.name != "bindings.rs"]
    modules = {module_of(src, p): p for p in files}
    edges: dict[str, set[str]] = {m: set() for m in modules}
    for module, path in modules.items():
        text = strip_comments(path.read_text(encoding="utf-8"))
        parts = [] if module == "crate" else module.split("::")
        targets = set()
        for segments in paths_after(text, "crate"):
            targets.add(resolve([], segments, modules))
        if parts:
            for segments in paths_after(text, "super"):
                targets.add(resolve(parts[:-1], segments, modules))
        if path.name in ("mod.rs", "lib.rs", "main.rs"):
            # `use child::…` is an import; `pub use child::…` is the module's front (a re-export).
            for m in re.finditer(r"^\s*use\s+([A-Za-z_][A-Za-z0-9_]*)::", text, flags=re.M):
                child = "::".join(parts + [m.group(1)])
                if child in modules:
                    targets.add(child)
        edges[module] = {t for t in targets if t != module}
    # lib.rs (the crate root) re-exports: it is the front, not a dependency of the modules below.
    for module in edges:
        edges[module].discard("crate")
    return edges


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    index, low, on_stack, stack, out = {}, {}, set(), [], []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    sys.setrecursionlimit(10000)
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def main() -> int:
    root = pathlib.Path(__file__).resolve().parent.parent
    crates = sys.argv[1:] or CRATES
    failed = False
    for crate in crates:
        edges = graph(root / crate)
        found = cycles(edges)
        arrows = sum(len(v) for v in edges.values())
        if found:
            failed = True
            print(f"{crate}: {len(edges)} modules, {arrows} imports, {len(found)} cycle(s):")
            for c in found:
                print(f"  {len(c)} modules: {', '.join(c)}")
        else:
            print(f"{crate}: {len(edges)} modules, {arrows} imports, no cycle")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
