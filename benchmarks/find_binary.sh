# Sourced by the benchmark scripts: find_binary PACKAGE PROGRAM [OVERRIDE]
# prints OVERRIDE if it is set, else the first executable PROGRAM in devel/lib/PACKAGE or devel_*/lib/PACKAGE
# of the workspace above benchmarks/; fails with a message naming PROGRAM when there is none.
find_binary() {
  local package=$1 program=$2 override=${3:-} root d
  if [[ -n "$override" ]]; then echo "$override"; return 0; fi
  root="$(dirname "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)")"
  for d in "$root"/devel/lib/"$package" "$root"/devel_*/lib/"$package"; do
    [[ -x "$d/$program" ]] && { echo "$d/$program"; return 0; }
  done
  echo "$program not built (catkin_make first)" >&2
  return 1
}
