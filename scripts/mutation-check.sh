#!/usr/bin/env bash
# Mutation check of the core's tests: puts each small bug of scripts/mutations.txt into a
# scratch copy of the tree, one at a time, builds the copy (its own build folder) and runs
# the tests that must catch it. Prints which mutations survive (their tests all pass) and
# exits 1 if any does; exits 2, loudly, if a mutation's original text is not in its file
# (the code moved: update the list), or if the tests fail on the unmutated copy.
# The working tree is never modified. Slow (a rebuild per mutation): not part of the tests,
# but for --names-only, which scripts/test.sh runs so that a list the code moved away from
# is noticed.
#
# Usage: scripts/mutation-check.sh [--quick] [--names-only] [--list FILE] [--only NAME]
#   --quick       only the mutations the list marks "quick" (a few)
#   --names-only  no copy, no build: only check that every entry's original text is in its
#                 file of the working tree (exactly once, or at its occurrence); a second or
#                 so, exits 2 where one is not (scripts/test.sh runs this)
#   --list FILE   another mutation list (default scripts/mutations.txt)
#   --only NAME   only the named mutation
# The copy builds with warnings allowed (a mutation may leave a variable unused).
# Environment: MUTATION_DIR (scratch folder, default $TMPDIR/sph-mutation-$USER; the
# build inside it is reused by later runs), JOBS (build jobs, default nproc).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
list=$root/scripts/mutations.txt
quick=0
names_only=0
only=
while [[ $# -gt 0 ]]; do
  case $1 in
    --quick) quick=1 ;;
    --names-only) names_only=1 ;;
    --list) list=$2; shift ;;
    --only) only=$2; shift ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "mutation-check: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
# Parses and checks the whole list against the files under TREE before anything is built:
# a text not found is an error (exit 2). Prints the plan (targets, then one mutation a line).
plan() {  # TREE
  python3 - "$list" "$1" "$quick" "$only" <<'EOF'
import sys
path, tree, quick, only = sys.argv[1], sys.argv[2], sys.argv[3] == "1", sys.argv[4]
targets, quick_targets, quick_names, mutations, errors = [], [], set(), [], []
for number, line in enumerate(open(path), 1):
    line = line.rstrip("\n")
    if not line.strip() or line.lstrip().startswith("#"):
        continue
    if line.startswith("targets "):
        targets += line.split()[1:]
        continue
    if line.startswith("quick-targets "):
        quick_targets += line.split()[1:]
        continue
    if line.startswith("quick "):
        quick_names.add(line.split()[1])
        continue
    if "\t" in line:
        errors.append(f"{path}:{number}: a tab (write the text with spaces)")
        continue
    fields = line.split(" @@ ")
    if len(fields) not in (5, 6):
        errors.append(f"{path}:{number}: expected 5 or 6 fields separated by ' @@ ', got {len(fields)}")
        continue
    name, file, original, replacement, regex = fields[:5]
    occurrence = int(fields[5]) if len(fields) == 6 else 0
    try:
        text = open(f"{tree}/{file}").read()
    except OSError as e:
        errors.append(f"{path}:{number}: {name}: cannot read {file}: {e.strerror}")
        continue
    count = text.count(original)
    if count == 0:
        errors.append(f"{path}:{number}: {name}: original text not found in {file} (the code moved?): {original}")
    elif occurrence == 0 and count > 1:
        errors.append(f"{path}:{number}: {name}: original text occurs {count} times in {file}; give the occurrence")
    elif occurrence > count:
        errors.append(f"{path}:{number}: {name}: occurrence {occurrence} of {count} in {file}")
    if any(m[0] == name for m in mutations):
        errors.append(f"{path}:{number}: mutation name {name} repeated")
    mutations.append((name, file, original, replacement, regex, max(occurrence, 1)))
for q in quick_names - {m[0] for m in mutations}:
    errors.append(f"{path}: quick mutation {q} is not in the list")
if only and only not in {m[0] for m in mutations}:
    errors.append(f"{path}: no mutation named {only}")
if not targets:
    errors.append(f"{path}: no 'targets' line")
if quick_names and not quick_targets:
    errors.append(f"{path}: no 'quick-targets' line for the quick mutations")
if errors:
    print("\n".join("mutation-check: ERROR: " + e for e in errors), file=sys.stderr)
    sys.exit(2)
print("targets\t" + " ".join(quick_targets if quick else targets))
for m in mutations:
    if (quick and m[0] not in quick_names) or (only and m[0] != only):
        continue
    print("\t".join(str(f) for f in m))
EOF
}

# --names-only: the list against the working tree itself, nothing copied or built.
if [[ $names_only -eq 1 ]]; then
  count=$(plan "$root" | tail -n +2 | wc -l)
  echo "mutation-check: all ${count} mutations name text that is in their files"
  exit 0
fi

scratch=${MUTATION_DIR:-${TMPDIR:-/tmp}/sph-mutation-${USER:-$(id -un)}}
mkdir -p "$scratch"
scratch=$(cd "$scratch" && pwd)  # absolute: the builds and tests below run in other folders
jobs=${JOBS:-$(nproc)}
tree=$scratch/tree
build=$scratch/build
# --quick builds only the quick-targets, in a build of its own without the renderer and the
# AVX2 and AVX-512 copies of the pair sweeps (the tests it runs take the baseline copy), at
# -O1 (its tests run in a second either way), so that scripts/test.sh can afford it.
build_options=()
if [[ $quick -eq 1 ]]; then
  build=$scratch/build-quick
  build_options=(-DSPH_BUILD_RENDER=OFF -DSPH_AVX2=OFF -DSPH_AVX512=OFF
                 "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG")
fi

# The scratch copy: the working tree's tracked and untracked, not ignored, files. A file is
# rewritten only where its content differs (so it gets a new time stamp and is rebuilt,
# while the reused build keeps the rest); files no longer in the tree are removed.
mkdir -p "$tree" "$build"
(cd "$root" && git ls-files -z -co --exclude-standard) | python3 -c '
import os, shutil, sys
root, tree = sys.argv[1], sys.argv[2]
wanted = {f for f in sys.stdin.read().split("\0") if f and os.path.isfile(os.path.join(root, f))}
for f in wanted:
    src, dst = os.path.join(root, f), os.path.join(tree, f)
    with open(src, "rb") as a:
        data = a.read()
    if os.path.isfile(dst):
        with open(dst, "rb") as b:
            if b.read() == data:
                continue
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    shutil.copyfile(src, dst)
    shutil.copymode(src, dst)
for folder, _, files in os.walk(tree):
    for name in files:
        path = os.path.join(folder, name)
        if os.path.relpath(path, tree) not in wanted:
            os.remove(path)
' "$root" "$tree"

plan "$tree" > "$scratch/plan.txt"
read -r _ targets < <(head -1 "$scratch/plan.txt")

# Replaces occurrence N of ORIGINAL in FILE by REPLACEMENT (fields as in the plan).
apply() {
  python3 - "$tree/$1" "$2" "$3" "$4" <<'EOF'
import sys
file, original, replacement, occurrence = sys.argv[1:5]
text = open(file).read()
at = -1
for _ in range(int(occurrence)):
    at = text.index(original, at + 1)
open(file, "w").write(text[:at] + replacement + text[at + len(original):])
EOF
}

build_and_test() {  # REGEX LOG: 0 when the tests pass, 1 when one fails, 3 when the build fails
  if ! cmake --build "$build" -j "$jobs" --target $targets > "$2" 2>&1; then return 3; fi
  (cd "$build" && ctest -j "$jobs" -R "$1" --no-tests=error >> "$2" 2>&1) && return 0 || return 1
}

echo "mutation-check: scratch copy $tree, build $build"
cmake -S "$tree" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSPH_BUILD_TESTS=ON \
  -DSPH_BUILD_BENCH=OFF -DSPH_WERROR=OFF "${build_options[@]}" > "$scratch/configure.log" 2>&1 || {
  cat "$scratch/configure.log"; exit 2; }

# The unmutated copy must pass every regex of the plan.
all_regex=$(tail -n +2 "$scratch/plan.txt" | cut -f5 | paste -sd '|')
if ! build_and_test "$all_regex" "$scratch/unmutated.log"; then
  echo "mutation-check: ERROR: the unmutated tree fails its tests ($scratch/unmutated.log)" >&2
  tail -30 "$scratch/unmutated.log" >&2
  exit 2
fi

survivors=()
total=0
while IFS=$'\t' read -r -u 3 name file original replacement regex occurrence; do
  total=$((total + 1))
  cp "$tree/$file" "$scratch/original"
  apply "$file" "$original" "$replacement" "$occurrence"
  status=0
  build_and_test "$regex" "$scratch/$name.log" || status=$?
  cp "$scratch/original" "$tree/$file"
  case $status in
    0) echo "SURVIVED  $name  ($file; tests $regex)"; survivors+=("$name") ;;
    1) echo "killed    $name" ;;
    3) echo "mutation-check: ERROR: $name does not compile ($scratch/$name.log)" >&2; exit 2 ;;
  esac
done 3< <(tail -n +2 "$scratch/plan.txt")

echo "mutation-check: ${#survivors[@]} of $total mutations survived"
[[ ${#survivors[@]} -eq 0 ]]
