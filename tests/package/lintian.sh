#!/usr/bin/env bash
# lintian on the three packages. Fails on any error or warning not in lintian-allowed.txt
# (each one there is explained in docs/INSTALL.md). Skips (77) without lintian.
# Usage: lintian.sh OUT_DIR ALLOWED_FILE
set -euo pipefail
out="$1"
allowed="$2"
if ! command -v lintian >/dev/null 2>&1; then
  echo "lintian is not installed (scripts/install-deps.sh installs it)"
  exit 77
fi
mapfile -t tags < <(grep -v '^\s*#' "$allowed" | awk 'NF {print $1}')
suppress=$(IFS=,; echo "${tags[*]}")
set +e
lintian --tag-display-limit 0 --fail-on error,warning ${suppress:+--suppress-tags "$suppress"} \
  "$out"/*.deb
rc=$?
set -e
echo "lintian exit $rc (suppressed, see docs/INSTALL.md: ${suppress:-none})"
exit $rc
