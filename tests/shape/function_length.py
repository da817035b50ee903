#!/usr/bin/python3
"""No function in the library's headers is longer than LIMIT lines (signature line to closing brace).

  function_length.py DIR [LIMIT]     every *.hpp below DIR; exit 1 and one line per long function
  function_length.py --self-test     the scanner on synthetic sources: a long function is found,
                                     a long class, namespace, lambda or control block is not

A text scan, not a parser: strings, character literals and // comments are blanked, then each
'{' whose preceding text ends as a function signature ends, `...) const {`, `...) -> T {`,
`...) requires C {`, and is not a control statement or a lambda, opens a function; its length
runs to the matching '}'. Functions inside a function (a local class's members) count as part of
the outer one.
"""
from __future__ import annotations

import pathlib
import re
import sys

SIGNATURE_END = re.compile(r"\)\s*(?:const|noexcept|override|final|&|&&|\s)*(?:->[^{;]*)?(?:requires[^{;]*)?$")
CONTROL = re.compile(r"\b(?:if|for|while|switch|catch)\s*\(.*\)\s*$|\b(?:else|do|try)\s*$")
LAMBDA = re.compile(r"\]\s*(?:\([^()]*(?:\([^()]*\)[^()]*)*\))?\s*(?:mutable\s*)?(?:->\s*[^{;]*)?$")


def blank(line: str) -> str:
    """The line without string and character literals and without its // comment."""
    line = re.sub(r'"(?:\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(?:\\.|[^'\\])*'", "''", line)
    return line.split("//", 1)[0]


def function_spans(text: str) -> list[tuple[int, int, str]]:
    """(first line, last line, signature tail) of every outermost function body in the source."""
    spans, stack, head = [], [], ""
    lines = text.splitlines()
    for number, raw in enumerate(lines, 1):
        line = blank(raw)
        start = 0
        for k, ch in enumerate(line):
            if ch == "{":
                sig = (head + " " + line[start:k]).strip()
                opens = bool(SIGNATURE_END.search(sig)) and not CONTROL.search(sig) and not LAMBDA.search(sig)
                outer = not any(is_fn for _, is_fn, _ in stack)
                stack.append((number, opens and outer, sig[-70:]))
                head, start = "", k + 1
            elif ch in "};":
                if ch == "}" and stack:
                    first, is_fn, sig = stack.pop()
                    if is_fn:
                        spans.append((first, number, sig))
                head, start = "", k + 1
        head = (head + " " + line[start:])[-500:]
    return spans


def long_functions(root: pathlib.Path, limit: int) -> list[str]:
    out = []
    for path in sorted(root.rglob("*.hpp")):
        for first, last, sig in function_spans(path.read_text()):
            if last - first + 1 > limit:
                out.append(f"{path}:{first}: {last - first + 1} lines: {sig.strip()}")
    return out


def self_test() -> None:
    body = "\n".join(f"  x += {k};" for k in range(70))
    cases = {
        f"int f(int x) {{\n{body}\n  return x;\n}}\n": [73],
        f"template <class T>\nauto g(T t) const -> T\n{{\n{body}\n}}\n": [72],
        f"namespace n {{\nstruct s {{\n  int a[80] = {{\n{body}\n}};\n}};\n}}\n": [],
        f"void h() {{\n  auto l = [&](int y) {{\n{body}\n  }};\n}}\n": [74],
        f"void k() {{\n  if (a) {{\n{body}\n  }}\n}}\n": [74],
        f"void m() {{ int a; }}\nclass c {{\n{body}\n}};\n": [1],
        'void q() { auto s = "{"; }\n': [1],
    }
    for src, want in cases.items():
        got = [last - first + 1 for first, last, _ in function_spans(src)]
        if got != want:
            raise SystemExit(f"self-test failed: want {want}, got {got} for\n{src[:120]}")
    print(f"self-test: {len(cases)} cases pass")


def main(argv: list[str]) -> int:
    if argv[1:] == ["--self-test"]:
        self_test()
        return 0
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    root, limit = pathlib.Path(argv[1]), int(argv[2]) if len(argv) == 3 else 60
    if not root.is_dir() or limit < 1:
        print(f"function_length.py: DIR = {root} must be a folder and LIMIT = {limit} >= 1", file=sys.stderr)
        return 2
    bad = long_functions(root, limit)
    for line in bad:
        print(line)
    n = sum(len(function_spans(p.read_text())) for p in root.rglob("*.hpp"))
    print(f"{n} functions in {root}: {len(bad)} longer than {limit} lines")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
