#!/usr/bin/env bash
# The installed unit: the keys the service needs, and `systemd-analyze verify` clean. Skips
# (77) without systemd-analyze.
# Usage: systemd_verify.sh ROOT
set -euo pipefail
root="$1"
unit="$root/lib/systemd/system/clickgo-agent.service"
if ! command -v systemd-analyze >/dev/null 2>&1; then
  echo "systemd-analyze is not installed"
  exit 77
fi
[ -f "$unit" ] || { echo "no unit $unit" >&2; exit 1; }
for key in "Restart=on-failure" "KillSignal=SIGTERM" "ProtectSystem=strict" "ProtectHome=yes" \
  "NoNewPrivileges=yes" "PrivateTmp=yes" "DevicePolicy=closed" "SupplementaryGroups=dialout video"; do
  grep -qx "$key" "$unit" || { echo "the unit lacks $key" >&2; exit 1; }
done
# verify runs against this machine's systemd units and checks that every command exists:
# the copy it reads points at the unpacked root's programs and configuration.
work=$(mktemp -d /tmp/clickgo-unit-XXXXXX)
trap 'rm -rf "$work"' EXIT
sed -e "s|/usr/bin/|$root/usr/bin/|g" -e "s|/etc/clickgo/|$root/etc/clickgo/|g" "$unit" \
  >"$work/clickgo-agent.service"
set +e
output=$(systemd-analyze verify --man=no "$work/clickgo-agent.service" 2>&1)
rc=$?
set -e
echo "$output"
if [ $rc -ne 0 ] || [ -n "$output" ]; then
  echo "systemd-analyze verify failed (exit $rc) or warned" >&2
  exit 1
fi
echo "systemd-analyze verify: clean"
