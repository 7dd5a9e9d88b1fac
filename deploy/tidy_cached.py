#!/usr/bin/python3
"""clang-tidy over the given sources, with a cache of its findings (deploy/lint.sh calls this).

A file's findings depend only on clang-tidy itself, the check configuration (.clang-tidy), the
compile flags and the text the compiler sees. The key is the SHA-256 of those four: clang-tidy's
version, .clang-tidy, the compile command with the checkout's path replaced, and the file
preprocessed (-E -P: every header it includes, without line markers, so a clone elsewhere on the
machine hits the same entries; the checkout's path, which __FILE__ spells into the text, is
replaced too). A hit replays the stored findings; a miss runs clang-tidy and
stores them. Preprocessing costs about a tenth of a clang-tidy run, so a tree this machine has
checked before is checked again in seconds, and any change that can change a finding (an edited
header included anywhere, a new flag, a new check) misses.

Usage: tidy_cached.py BUILD_DIR FILE...   (FILE relative to the checkout root, the current dir)
Environment: AQUAVIS_TIDY_CACHE (default ~/.cache/aquavis-tidy); AQUAVIS_TIDY_CACHE=off: none.
Prints each finding line ("path:line:col: warning: ..."), then "tidy: N files, H cached" on
stderr; exits 1 on findings, 2 on a usage or tool error.
"""
import concurrent.futures
import hashlib
import json
import os
import re
import shlex
import subprocess
import sys

FINDING = re.compile(r"^/.*(warning|error):")


def compile_commands(build):
    with open(os.path.join(build, "compile_commands.json"), encoding="utf-8") as f:
        return {os.path.realpath(e["file"]): e for e in json.load(f)}


def preprocess_args(entry):
    """The entry's compiler command turned into one that preprocesses to stdout."""
    args = shlex.split(entry["command"]) if "command" in entry else list(entry["arguments"])
    while args and os.path.basename(args[0]) == "ccache":
        args = args[1:]
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
            continue
        if a in ("-o", "-MF", "-MT", "-MQ"):
            skip = True
            continue
        if a in ("-c", "-MD", "-MMD"):
            continue
        out.append(a)
    return out + ["-E", "-P", "-o", "-"]


def key_of(root, version, config, entry):
    h = hashlib.sha256()
    h.update(version)
    h.update(config)
    h.update(entry["command" if "command" in entry else "file"].replace(root, "@ROOT@").encode())
    pre = subprocess.run(preprocess_args(entry), cwd=entry["directory"], capture_output=True)
    if pre.returncode != 0:
        return None  # cannot preprocess: no caching, clang-tidy will say why
    # __FILE__ in our own inline code (and in the generated headers' checks) spells the checkout.
    h.update(pre.stdout.replace(root.encode(), b"@ROOT@"))
    return h.hexdigest()


def tidy(build, path):
    """The findings in our own files: not the system's, not the code generated into the build."""
    run = subprocess.run(["clang-tidy", "-p", build, "--quiet", path], capture_output=True,
                         text=True)
    return "\n".join(l for l in run.stdout.splitlines()
                     if FINDING.match(l) and not l.startswith("/usr/") and
                     not l.startswith(build + os.sep))


def check(root, build, cache, version, config, entries, path):
    entry = entries.get(os.path.realpath(path))
    if entry is None:
        return path, None, False  # not compiled in this build: nothing to check
    key = key_of(root, version, config, entry) if cache else None
    stored = os.path.join(cache, key) if key else None
    if stored and os.path.exists(stored):
        with open(stored, encoding="utf-8") as f:
            return path, f.read(), True
    found = tidy(build, path)
    if stored:
        tmp = "%s.%d" % (stored, os.getpid())
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(found)
        os.replace(tmp, stored)
    return path, found, False


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    build, files = os.path.realpath(argv[0]), argv[1:]
    root = os.getcwd()
    cache = os.environ.get("AQUAVIS_TIDY_CACHE",
                           os.path.join(os.path.expanduser("~"), ".cache", "aquavis-tidy"))
    if cache == "off":
        cache = None
    else:
        os.makedirs(cache, exist_ok=True)
    try:
        version = subprocess.run(["clang-tidy", "--version"], capture_output=True,
                                 check=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        print("tidy: clang-tidy: %s" % e, file=sys.stderr)
        return 2
    with open(os.path.join(root, ".clang-tidy"), "rb") as f:
        config = f.read()
    entries = compile_commands(build)
    findings, hits, checked = set(), 0, 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        jobs = [pool.submit(check, root, build, cache, version, config, entries, p) for p in files]
        for job in concurrent.futures.as_completed(jobs):
            _, found, hit = job.result()
            if found is None:
                continue
            checked += 1
            hits += hit
            findings.update(l for l in found.splitlines() if l)
    for line in sorted(findings):
        print(line)
    print("tidy: %d files, %d cached" % (checked, hits), file=sys.stderr)
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
