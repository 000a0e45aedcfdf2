#!/usr/bin/env python3
"""c_sizes.py - the size limits of the hand-written C (issue 9): no function longer than 100 lines,
no file longer than 700 lines.

Python 3 standard library only; nothing is compiled. Run from anywhere:

    python3 tests/make/c_sizes.py [--top N]

prints the N (default 3) longest functions and largest files, then every one over a limit, and exits 1
when there is one. `make check-build` runs the same check (test `c-sizes` of check_build.py).

What is measured (the .c, .h and .cpp files of the tree outside tests/, third_party/ and build/):
* a function's length is the number of lines from the line of its opening brace to the line of its
  closing brace, both included (a one-line body is 1). A function is a brace block at file level that
  follows a closing parenthesis; comments, string and character literals and preprocessor lines are
  blanked first (their newlines kept), so braces inside them do not count.
* a file's length is its number of lines.
Left out of the file limit (their functions are still measured):
* generated files: those whose first 12 lines say "do not edit" (libpolvis/polvis_cie.c, ...);
* ALLOWED_FILES below, each with its reason: the public header polvis.h.
"""

import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAX_FUNCTION_LINES = 100
MAX_FILE_LINES = 700
SKIP_DIRS = ("tests/", "third_party/", "build/")
SUFFIXES = (".c", ".h", ".cpp")
GENERATED_MARK = re.compile(r"do not edit", re.I)
# Files allowed above the file limit, and why.
_PUBLIC_HEADER_WHY = ("the public header: one file that users include, its declarations documented in place "
                      "(668 lines when the limit was set)")
ALLOWED_FILES = {
    "libpolvis/polvis.h": _PUBLIC_HEADER_WHY,
    "include/polvis.h": _PUBLIC_HEADER_WHY,  # its place once it moves out of libpolvis/ (issue 9)
}


def tree_sources(root=ROOT):
    """The C sources of the tree, relative to root: those git tracks, or in a copy without .git every
    such file outside build/, .venv/ and dot folders."""
    files = None
    if os.path.exists(os.path.join(root, ".git")):
        try:
            p = subprocess.run(["git", "ls-files"] + ["*" + s for s in SUFFIXES], cwd=root,
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, universal_newlines=True)
            if p.returncode == 0:
                files = [f for f in p.stdout.split() if os.path.isfile(os.path.join(root, f))]
        except OSError:
            pass
    if files is None:
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if not x.startswith(".") and x not in ("build", "__pycache__")]
            files += [os.path.relpath(os.path.join(d, n), root) for n in names if n.endswith(SUFFIXES)]
    files = [f.replace(os.sep, "/") for f in files]
    return sorted(f for f in files if f.endswith(SUFFIXES) and not f.startswith(SKIP_DIRS))


def _blank(m):
    return "".join(c if c == "\n" else " " for c in m.group(0))


# One pass, left to right, so that a quote inside a comment or a comment marker inside a string is
# taken for what it is: comments, strings, character literals, preprocessor lines (with continuations).
_TOKENS = re.compile(r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'|^[ \t]*#(?:\\\n|[^\n])*',
                     re.S | re.M)


def strip_code(src):
    """src with comments, literals and preprocessor lines blanked (same length, same newlines)."""
    return _TOKENS.sub(_blank, src)


def _function_name(code, close):
    """The name before the parameter list that ends at code[close] == ')' (skipping trailing macro
    calls such as TOOL_PRINTF(1, 2)); '?' when there is none."""
    while close >= 0 and code[close] == ")":
        depth, i = 0, close
        while i >= 0:
            if code[i] == ")":
                depth += 1
            elif code[i] == "(":
                depth -= 1
                if depth == 0:
                    break
            i -= 1
        m = re.search(r"(\w+)\s*$", code[:max(i, 0)])
        if not m:  # a name made by a macro: POLVIS__K(polvis__shade_block)(...)
            m = re.search(r"\w+\s*\(\s*(\w+)\s*\)\s*$", code[:max(i, 0)])
            return m.group(1) if m else "?"
        j = m.start() - 1
        while j >= 0 and code[j].isspace():
            j -= 1
        if j >= 0 and code[j] == ")" and m.group(1).isupper():  # f(void) MACRO(args) {
            close = j
            continue
        return m.group(1)
    return "?"


def functions(src):
    """[(length in lines, name, line of the opening brace)] of the functions in C source text src.
    Raises ValueError when the braces do not balance (the measure would be wrong)."""
    code = strip_code(src)
    out = []
    depth, line, start, name = 0, 1, None, None
    for i, ch in enumerate(code):
        if ch == "\n":
            line += 1
        elif ch == "{":
            if depth == 0:
                j = i - 1
                while j >= 0 and code[j].isspace():
                    j -= 1
                if j >= 0 and code[j] == ")":
                    start, name = line, _function_name(code, j)
                else:
                    start = None
            depth += 1
        elif ch == "}":
            depth -= 1
            if depth < 0:
                raise ValueError("unbalanced '}' at line %d" % line)
            if depth == 0 and start is not None:
                out.append((line - start + 1, name, start))
                start = None
    if depth != 0:
        raise ValueError("%d unclosed '{' at the end" % depth)
    return out


def is_generated(src):
    return bool(GENERATED_MARK.search("\n".join(src.splitlines()[:12])))


def measure(root=ROOT):
    """(functions [(lines, path, name, line)], files [(lines, path, why exempt or None)], errors)."""
    funcs, files, errors = [], [], []
    for f in tree_sources(root):
        with open(os.path.join(root, f), encoding="utf-8", errors="replace") as fh:
            src = fh.read()
        exempt = "generated" if is_generated(src) else ALLOWED_FILES.get(f)
        files.append((src.count("\n") + (0 if src.endswith("\n") or not src else 1), f, exempt))
        try:
            funcs += [(n, f, name, ln) for n, name, ln in functions(src)]
        except ValueError as e:
            errors.append("%s: %s" % (f, e))
    funcs.sort(key=lambda t: (-t[0], t[1], t[3]))
    files.sort(key=lambda t: (-t[0], t[1]))
    return funcs, files, errors


def check(root=ROOT, top=3):
    """(ok, report lines). The report starts with the longest `top` functions and largest files."""
    funcs, files, errors = measure(root)
    long_f = [t for t in funcs if t[0] > MAX_FUNCTION_LINES]
    big = [t for t in files if t[0] > MAX_FILE_LINES and not t[2]]
    lines = ["longest functions: " + ", ".join("%s %s() %d" % (p, n, k) for k, p, n, _ in funcs[:top]),
             "largest files: " + ", ".join("%s %d%s" % (p, k, " (exempt: %s)" % ("generated" if w == "generated"
                                                                                else "allowed") if w else "")
                                           for k, p, w in files[:top])]
    lines += ["function over %d lines: %s:%d %s() %d lines" % (MAX_FUNCTION_LINES, p, ln, n, k)
              for k, p, n, ln in long_f]
    lines += ["file over %d lines: %s %d lines" % (MAX_FILE_LINES, p, k) for k, p, _ in big]
    lines += ["cannot measure %s" % e for e in errors]
    return not (long_f or big or errors), lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--top", type=int, default=3, help="how many of the longest to print (default 3)")
    a = ap.parse_args()
    ok, lines = check(top=a.top)
    for l in lines:
        print(l)
    print("c-sizes: %s (functions <= %d lines, files <= %d lines)" % ("ok" if ok else "FAILED",
                                                                       MAX_FUNCTION_LINES, MAX_FILE_LINES))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
