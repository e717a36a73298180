#!/usr/bin/env python3
"""Checks the source layout: no include runs upwards between the layers, no two files include
each other in a loop, and few functions run over 100 lines.

Layers, lowest first (a file may include its own layer and the ones below):
  psy, giraffe          the two solver libraries, independent of each other
  io                    coupling/io: the application layer both executables share (needs psy)
  coupling              coupling/src, coupling/include: grain-rod contact and the coupled host
  app, python           coupling/app (the two mains) and python/ (the module)
A loop is counted between modules: a header, its source file and its private X_impl.hpp are one
module.

Usage: scripts/check_layout.py [--max-long N]   (exit 1 when a rule is broken)
"""
import argparse
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LAYERS = {
    "psy": (0, {"psy"}),
    "giraffe": (0, {"giraffe"}),
    "io": (1, {"psy", "io"}),
    "coupling": (2, {"psy", "giraffe", "io", "coupling"}),
    "app": (3, {"psy", "giraffe", "io", "coupling"}),
    "python": (3, {"psy", "giraffe", "io", "coupling", "python"}),
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def layer_of(path: Path) -> str | None:
    rel = path.relative_to(ROOT).parts
    if rel[0] == "psy" and rel[1] in ("src", "include"):
        return "psy"
    if rel[0] == "giraffe" and rel[1] in ("src", "include"):
        return "giraffe"
    if rel[0] == "coupling":
        return {"io": "io", "app": "app"}.get(rel[1], "coupling" if rel[1] in ("src", "include") else None)
    if rel[0] == "python" and rel[1] == "src":
        return "python"
    return None


def layer_of_include(name: str, including: Path) -> str:
    head = name.split("/")[0]
    if head in ("psy", "giraffe", "io", "coupling"):
        return head
    return layer_of(including)  # a private header beside the file


def sources():
    for pattern in ("psy/**/*.[ch]pp", "giraffe/**/*.[ch]pp", "coupling/**/*.[ch]pp", "python/src/*.[ch]pp"):
        for path in sorted(ROOT.glob(pattern)):
            if layer_of(path):
                yield path


def module_name(stem: str) -> str:
    return stem[:-len("_impl")] if stem.endswith("_impl") else stem  # a class's private half


def module_of(path: Path) -> str:
    return f"{layer_of(path)}:{module_name(path.stem)}"


def module_of_include(name: str, including: Path) -> str:
    return f"{layer_of_include(name, including)}:{module_name(Path(name).stem)}"


def strip_comments_and_strings(text: str) -> str:
    """The text with comments, string and character literals blanked (newlines kept)."""
    text = re.sub(r'R"\((.|\n)*?\)"', lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)
    return pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def long_functions(path: Path, limit: int):
    """Bodies of functions (braces at namespace scope after a parameter list) longer than
    `limit` lines, with the line where each starts."""
    text = strip_comments_and_strings(path.read_text())
    out = []
    stack = []  # per open brace: "scope" (namespace, class) or a function's start line
    last = 0    # where the text before the current brace began
    for i, c in enumerate(text):
        if c in ";}":
            if c == "}" and stack:
                kind = stack.pop()
                if isinstance(kind, tuple):
                    start_line, name = kind
                    lines = text.count("\n", 0, i) - start_line - 1
                    if lines > limit:
                        out.append((lines, f"{path.relative_to(ROOT)}:{start_line + 1}", name))
            last = i + 1
        elif c == "{":
            head = text[last:i]
            inside_function = any(isinstance(k, tuple) for k in stack)
            if inside_function:
                stack.append("block")
            elif re.search(r"\b(namespace|struct|class|union|enum)\b", head) and ")" not in head.split("{")[-1][-2:]:
                stack.append("scope")
            elif ")" in head:
                start_line = text.count("\n", 0, i)
                name = " ".join(head.split())[-90:]
                stack.append((start_line, name))
            else:
                stack.append("scope")  # an initialiser or an extern "C" block
            last = i + 1
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-long", type=int, default=2, help="functions over 100 lines allowed (default 2)")
    args = ap.parse_args()
    broken = 0
    edges: dict[str, set[str]] = {}
    long = []
    for path in sources():
        layer = layer_of(path)
        _, allowed = LAYERS[layer]
        me = module_of(path)
        for name in INCLUDE.findall(path.read_text()):
            target = layer_of_include(name, path)
            if target not in allowed:
                print(f"upward include: {path.relative_to(ROOT)} ({layer}) includes \"{name}\" ({target})")
                broken += 1
            other = module_of_include(name, path)
            if other != me:
                edges.setdefault(me, set()).add(other)
        if path.suffix == ".cpp":
            long += long_functions(path, 100)
    # loops: a depth-first search for back edges
    state: dict[str, int] = {}
    loops = []

    def visit(node, trail):
        state[node] = 1
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                loops.append(trail[trail.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, trail + [nxt])
        state[node] = 2

    for node in sorted(edges):
        if node not in state:
            visit(node, [node])
    for loop in loops:
        print("include loop: " + " -> ".join(loop))
        broken += 1
    long.sort(reverse=True)
    for n, where, name in long:
        print(f"{n} lines: {where} {name}")
    if len(long) > args.max_long:
        print(f"{len(long)} functions over 100 lines (at most {args.max_long})")
        broken += 1
    print(f"layout: {broken} rule(s) broken" if broken else "layout: no upward include, no loop, "
          f"{len(long)} function(s) over 100 lines")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
