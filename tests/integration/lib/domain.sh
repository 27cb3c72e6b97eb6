# Source this, then call walk_reserve_domain: sets DOMAIN to a DDS domain id in [100, 232] that
# no other process holds (same flock files as walk::testing::uniqueTestDomainId(), tests/support).
# The lock is held by this shell until it exits.
walk_reserve_domain() {
  local dir=/tmp/walk-dds-domains d i start
  mkdir -p "$dir" 2>/dev/null; chmod 1777 "$dir" 2>/dev/null
  start=$(( $$ % 133 ))
  for i in $(seq 0 132); do
    d=$(( 100 + (start + i) % 133 ))
    exec {WALK_DOMAIN_FD}>>"$dir/$d.lock" || continue
    if flock -n "$WALK_DOMAIN_FD"; then
      DOMAIN=$d
      return 0
    fi
    exec {WALK_DOMAIN_FD}>&-
  done
  echo "FAIL: every test domain id in [100, 232] is locked" >&2
  return 1
}
