#!/usr/bin/python3
"""deploy/tidy_cached.py's key: the same for the same file in two checkouts (paths, __FILE__),
different when anything that can change a finding changes (an included header, a flag, the
check configuration). Builds a two-file project in two temporary checkouts; no clang-tidy run.
Usage: tidy_cache_test.py SOURCE_DIR"""
import importlib.util
import json
import os
import sys
import tempfile

spec = importlib.util.spec_from_file_location(
    "tidy_cached", os.path.join(sys.argv[1], "deploy", "tidy_cached.py"))
tidy = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tidy)


def checkout(base, header_text, flags=""):
    root = os.path.join(base, "repo")
    os.makedirs(os.path.join(root, "build"))
    with open(os.path.join(root, "a.h"), "w") as f:
        f.write(header_text)
    with open(os.path.join(root, "a.cc"), "w") as f:
        f.write('#include "a.h"\nconst char* where() { return __FILE__; }\n')
    entry = {"directory": os.path.join(root, "build"),
             "command": "c++ %s -I%s -o a.o -c %s/a.cc" % (flags, root, root),
             "file": os.path.join(root, "a.cc")}
    with open(os.path.join(root, "build", "compile_commands.json"), "w") as f:
        json.dump([entry], f)
    return root, entry


def key(root, entry, config=b"Checks: '-*,bugprone-*'"):
    return tidy.key_of(root, b"clang-tidy 14", config, entry)


failures = []
with tempfile.TemporaryDirectory() as one, tempfile.TemporaryDirectory() as two:
    r1, e1 = checkout(one, "int f();\n")
    r2, e2 = checkout(two, "int f();\n")
    k1, k2 = key(r1, e1), key(r2, e2)
    if k1 is None or k1 != k2:
        failures.append("the same file in two checkouts has two keys")
    with tempfile.TemporaryDirectory() as three:
        r3, e3 = checkout(three, "int f();\nint g();\n")
        if key(r3, e3) == k1:
            failures.append("an edited header keeps the key")
    with tempfile.TemporaryDirectory() as four:
        r4, e4 = checkout(four, "int f();\n", flags="-DNDEBUG")
        if key(r4, e4) == k1:
            failures.append("a new flag keeps the key")
    if key(r1, e1, config=b"Checks: '-*'") == k1:
        failures.append("a new check configuration keeps the key")
    if tidy.preprocess_args({"command": "ccache c++ -MD -MF x.d -o a.o -c a.cc"}) != \
            ["c++", "a.cc", "-E", "-P", "-o", "-"]:
        failures.append("the preprocessing command keeps a compile-only flag")
for f in failures:
    print("tidy cache:", f, file=sys.stderr)
print("tidy cache: %s" % ("broken" if failures else "keys hold"))
sys.exit(1 if failures else 0)
