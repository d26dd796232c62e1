#!/usr/bin/env bash
# The thread-safety analysis really checks: thread_safety_violation.cc compiles with the lock
# held and fails to compile, naming the guarded member, once it is touched without it.
#   thread_safety_check.sh CLANG++ SOURCE_ROOT
set -euo pipefail
clang=$1 root=$2
src=$root/tests/unit/common/util/thread_safety_violation.cc
flags=(-std=c++20 -fsyntax-only -Wthread-safety -Werror=thread-safety -I "$root")
if ! "$clang" "${flags[@]}" "$src"; then
  echo "FAIL: the guarded access with its lock held did not compile" >&2
  exit 1
fi
if out=$("$clang" "${flags[@]}" -DCFSNAV_UNGUARDED_ACCESS "$src" 2>&1); then
  echo "FAIL: an access to a CFSNAV_GUARDED_BY member without its mutex compiled" >&2
  exit 1
fi
if ! grep -q "writing variable 'count_' requires holding mutex 'mu_'" <<<"$out"; then
  echo "FAIL: the compile failed for another reason:" >&2
  echo "$out" >&2
  exit 1
fi
echo "the unguarded access is refused, as it should be:"
echo "$out" | grep 'requires holding'
