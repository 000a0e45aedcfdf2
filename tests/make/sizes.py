#!/usr/bin/env python3
"""sizes.py - the size limits of the code, in every language (issue 9 for C, issue 18 for Python and
JavaScript): no function longer than 100 lines, no file longer than 700 lines, tests included.

Python 3.8+ standard library only; nothing is compiled or run. Run from anywhere:

    python3 tests/make/sizes.py [--top N]

prints, per language, the N (default 3) longest functions and largest files, then every one over a
limit, and exits 1 when there is one. `make check-build` runs the same check (test `sizes` of
check_build.py; the measurers' own tests are `sizes-measurer-c`, `-py`, `-js`).

What is measured: every file of the tree (git-tracked, or in a copy without .git every file outside
build/, node_modules/ and dot folders), outside third_party/ and build/:
* C: *.c, *.h, *.cpp; functions as c_sizes.py finds them (opening to closing brace);
* Python: *.py and scripts whose first line is a python shebang (conformance/run); functions as
  py_sizes.py finds them (`def` line to last line, decorators not counted);
* JavaScript: *.js, *.mjs, *.cjs and scripts with a node shebang (conformance/adapters/polvis-js);
  functions as js_sizes.py finds them (opening to closing brace).
A file's length is its number of lines. The only exemptions, each named here:
* GENERATED: generated tables, left out of the file limit (their functions are still measured); each
  must say "do not edit" in its first 12 lines, so that a name left here after a file stopped being
  generated is caught;
* PUBLIC_HEADER: the public header's documentation: the lines of include/polvis.h that hold only
  comment (or are inside one) do not count towards its file length.
KNOWN_OFFENDERS (below) lists files that other branches of issue 18 are still cutting down; see there.
"""

import argparse
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import c_sizes  # noqa: E402
import js_sizes  # noqa: E402
import py_sizes  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAX_FUNCTION_LINES = 100
MAX_FILE_LINES = 700
SKIP_DIRS = ("third_party/", "build/")
LANGUAGES = (("C", (".c", ".h", ".cpp"), None, c_sizes.functions),
             ("Python", (".py",), re.compile(r"^#!.*\bpython"), py_sizes.functions),
             ("JavaScript", (".js", ".mjs", ".cjs"), re.compile(r"^#!.*\bnode\b"), js_sizes.functions))

# Generated tables: file -> what generates it. Left out of the file limit only.
GENERATED = {
    "libpolvis/polvis_cie.c": "libpolvis/gen/gen_cie_table.py",
    "libpolvis/polvis_cie_xz.c": "libpolvis/gen/gen_cie_xz_table.py",
    "libpolvis/polvis_enc_table.h": "libpolvis/gen/gen_enc_table.py",
}
GENERATED_MARK = re.compile(r"do not edit", re.I)
# The public header: one file that users include, its declarations documented in place. Its comment
# lines do not count towards its length.
PUBLIC_HEADER = "include/polvis.h"

# ---- KNOWN_OFFENDERS: interim only; the ONE place to empty when issue 18 is merged -------------------
# Files over a limit that other branches of issue 18 are cutting down at the same time (tests/cli on
# floors-clitests, tests/unit, web/). Listed, they are reported but do not fail the check; a file listed
# here that is no longer over any limit fails it ("take it off the list"), so the list can only shrink.
# When every branch is merged it must be empty: KNOWN_OFFENDERS = {}.
KNOWN_OFFENDERS = {}


def language_of(path, first_line):
    """(name, function finder) of the language of a file, or None when it is not measured."""
    for name, suffixes, shebang, finder in LANGUAGES:
        if path.endswith(suffixes):
            return name, finder
    if "." not in os.path.basename(path):
        for name, suffixes, shebang, finder in LANGUAGES:
            if shebang and shebang.match(first_line):
                return name, finder
    return None


def tree_files(root=ROOT):
    """Every file of the tree, relative to root, with / separators: those git tracks, or in a copy
    without .git every file outside build/, node_modules/, __pycache__/ and dot folders. Symbolic links
    are left out (their target is measured: bindings/python/polvis/_pngread.py)."""
    files = None
    if os.path.exists(os.path.join(root, ".git")):
        try:
            p = subprocess.run(["git", "ls-files", "-z"], cwd=root, stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL)
            if p.returncode == 0:
                files = [f for f in p.stdout.decode("utf-8", "replace").split("\0")
                         if f and os.path.isfile(os.path.join(root, f))
                         and not os.path.islink(os.path.join(root, f))]
        except OSError:
            pass
    if files is None:
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if not x.startswith(".") and x not in ("build", "__pycache__",
                                                                              "node_modules")]
            files += [os.path.relpath(os.path.join(d, n), root) for n in names
                      if not os.path.islink(os.path.join(d, n))]
    files = [f.replace(os.sep, "/") for f in files]
    return sorted(f for f in files if not f.startswith(SKIP_DIRS))


def file_lines(src):
    return src.count("\n") + (0 if src.endswith("\n") or not src else 1)


def code_lines(src):
    """The lines of C text src that hold something besides comments (blank lines count)."""
    blanked = re.sub(r"/\*.*?\*/|//[^\n]*", lambda m: re.sub(r"[^\n]", "\0", m.group(0)), src, flags=re.S)
    return sum(1 for line in blanked.splitlines() if not line.strip() or line.replace("\0", "").strip())


def measure(root=ROOT, generated=None, public_header=PUBLIC_HEADER):
    """{language: (functions [(lines, path, name, line)], files [(lines, path, exempt or None)])},
    errors. A file of GENERATED (or `generated`) is exempt "generated"; the public header is measured
    by its lines without its comment lines (exempt "documentation")."""
    generated = GENERATED if generated is None else generated
    out, errors = {name: ([], []) for name, _, _, _ in LANGUAGES}, []
    for f in tree_files(root):
        try:
            with open(os.path.join(root, f), encoding="utf-8", errors="replace") as fh:
                src = fh.read()
        except OSError as e:
            errors.append("%s: %s" % (f, e))
            continue
        lang = language_of(f, src.split("\n", 1)[0])
        if lang is None:
            continue
        funcs, files = out[lang[0]]
        n, exempt = file_lines(src), None
        if f in generated:
            if not GENERATED_MARK.search("\n".join(src.splitlines()[:12])):
                errors.append("%s: listed in GENERATED but does not say \"do not edit\" in its first 12 "
                              "lines (no longer generated? take it off the list)" % f)
            exempt = "generated"
        elif f == public_header:
            n, exempt = code_lines(src), "documentation"
        files.append((n, f, exempt))
        try:
            funcs += [(k, f, name, ln) for k, name, ln in lang[1](src)]
        except ValueError as e:
            errors.append("%s: %s" % (f, e))
    errors += ["%s: listed in GENERATED but not in the tree (moved? update sizes.py)" % g
               for g in sorted(generated) if not os.path.isfile(os.path.join(root, g))]
    for funcs, files in out.values():
        funcs.sort(key=lambda t: (-t[0], t[1], t[3]))
        files.sort(key=lambda t: (-t[0], t[1]))
    return out, errors


def _called(name):
    return name if name.endswith(")") else name + "()"


def _summary(lang, funcs, files, top):
    return ["%s: longest functions: %s; largest files: %s" % (
        lang, ", ".join("%s %s %d" % (p, _called(n), k) for k, p, n, _ in funcs[:top]) or "none",
        ", ".join("%s %d%s" % (p, k, {None: "", "generated": " (generated)", "documentation": " (without its "
                                     "comment lines)"}[w]) for k, p, w in files[:top]) or "none")]


def check(root=ROOT, top=3, generated=None, known=None):
    """(ok, report lines, known offenders still over). The report starts with one summary line per
    language (the longest `top` functions and largest files), then every file and function over a
    limit that is not a known offender, then the known offenders, then what cannot be measured."""
    known = KNOWN_OFFENDERS if known is None else known
    measured, errors = measure(root, generated)
    lines, over = [], []      # over: [(path, message)]
    for lang, (funcs, files) in measured.items():
        lines += _summary(lang, funcs, files, top)
        over += [(p, "%s function over %d lines: %s:%d %s %d lines"
                  % (lang, MAX_FUNCTION_LINES, p, ln, _called(name), k))
                 for k, p, name, ln in funcs if k > MAX_FUNCTION_LINES]
        over += [(p, "%s file over %d lines: %s %d lines" % (lang, MAX_FILE_LINES, p, k))
                 for k, p, exempt in files if k > MAX_FILE_LINES and exempt != "generated"]
    still_over = sorted({p for p, _ in over} & set(known))
    lines += [m for p, m in over if p not in known]
    lines += ["known offender (%s): %s" % (known[p], m) for p, m in over if p in known]
    lines += ["%s is in KNOWN_OFFENDERS but within the limits now: take it off the list" % p
              for p in sorted(set(known) - set(still_over))]
    lines += ["cannot measure %s" % e for e in errors]
    ok = not errors and all(p in known for p, _ in over) and len(still_over) == len(known)
    return ok, lines, still_over


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--top", type=int, default=3, help="how many of the longest to print (default 3)")
    a = ap.parse_args()
    ok, lines, known = check(top=a.top)
    for line in lines:
        print(line)
    print("sizes: %s (functions <= %d lines, files <= %d lines%s)" % (
        "ok" if ok else "FAILED", MAX_FUNCTION_LINES, MAX_FILE_LINES,
        "; %d known offenders left" % len(known) if known else ""))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
