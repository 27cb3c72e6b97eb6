#!/usr/bin/env bash
# Makes the DDS Security material of the walking controller: a certificate authority, one
# identity (key + certificate) per service, the governance document and one permissions document
# per identity, both signed by the CA (S/MIME). Generated, never committed.
#   deploy/security/make-security.sh [OUT_DIR]        (default: build/security)
# Layout of OUT_DIR (see deploy/security/README.md):
#   ca/ca.pem ca/ca.key  governance.xml governance.p7s
#   identities/<name>/{key.pem,cert.pem,permissions.xml,permissions.p7s}
# The material is written to a fresh folder beside OUT_DIR and moved into place at the end, so a
# reader never sees half of it. Exit codes: 0 done; 1 a tool failed; 2 bad arguments.
set -euo pipefail
set -f  # topic patterns like "*" are words, not file globs
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,10p' "$0"; exit 0; fi
[ $# -le 1 ] || { echo "make-security.sh: expected at most one argument OUT_DIR, got $#" >&2; exit 2; }
OUT="${1:-$ROOT/build/security}"
command -v openssl >/dev/null || { echo "make-security.sh: openssl not found" >&2; exit 1; }
ORG="walk-controller"
DAYS=3650

# Topics (common/dds/topics.hpp).
S=plant/state GT=plant/ground_truth CS=estimator/com_state FP=planner/footstep_plan
CP=mpc/com_plan JC=wbc/joint_command WD=wbc/diagnostics PT=injector/perturbation WC=walk/command
ST=system/status

# identity | topics it may publish | topics it may subscribe to ("*" = every topic).
# Only walk-wbc publishes joint commands, only walk-injector and walkctl publish perturbations,
# only the plants publish the plant state; the recorder reads everything.
RULES=(
  "walk-plant|$S $GT $ST|$JC $PT $CP $ST"
  "walk-lipm-plant|$S $GT $ST|$JC $PT $CP $ST"
  "walk-estimator|$CS $ST|$S $FP $ST"
  "walk-planner|$FP $ST|$WC $CS $ST"
  "walk-mpc|$CP $ST|$CS $FP $ST"
  "walk-mpc-standby|$CP $ST|$CS $FP $ST"
  "walk-wbc|$JC $WD $ST|$CP $CS $S $FP $ST"
  "walk-injector|$PT $ST|$S $GT $ST"
  "walk-recorder|$ST|*"
  "walkctl|$WC $PT|*"
  "walk-launch||$ST"
)

PARENT="$(dirname "$OUT")"
mkdir -p "$PARENT"
TMP="$(mktemp -d "$PARENT/.security.XXXXXX")"
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$TMP/ca" "$TMP/identities"
quiet() { "$@" 2>"$TMP/openssl.err" || { echo "make-security.sh: failed: $*" >&2; cat "$TMP/openssl.err" >&2; exit 1; }; }

# Certificate authority: signs the identities, the governance and the permissions.
quiet openssl ecparam -name prime256v1 -genkey -noout -out "$TMP/ca/ca.key"
quiet openssl req -new -x509 -sha256 -days "$DAYS" -key "$TMP/ca/ca.key" -out "$TMP/ca/ca.pem" \
  -subj "/O=$ORG/CN=walk-ca"

NOT_BEFORE="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
NOT_AFTER="$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)"
ALL_DOMAINS="<domains><id_range><min>0</min><max>232</max></id_range></domains>"

sign() {  # sign IN OUT
  quiet openssl smime -sign -text -in "$1" -out "$2" -signer "$TMP/ca/ca.pem" -inkey "$TMP/ca/ca.key"
}

topics_xml() {  # topics_xml "a b c" -> <topic>a</topic>...
  local t out=""
  for t in $1; do out+="<topic>$t</topic>"; done
  printf '%s' "$out"
}

# Governance: only authenticated participants join; discovery, liveliness and every topic's
# data and submessages are encrypted; reads and writes are checked against the permissions.
cat > "$TMP/governance.xml" <<GOV
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $ALL_DOMAINS
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
GOV
sign "$TMP/governance.xml" "$TMP/governance.p7s"

for rule in "${RULES[@]}"; do
  IFS='|' read -r name pubs subs <<<"$rule"
  d="$TMP/identities/$name"
  mkdir -p "$d"
  quiet openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem"
  quiet openssl req -new -sha256 -key "$d/key.pem" -out "$d/cert.csr" -subj "/O=$ORG/CN=$name"
  quiet openssl x509 -req -sha256 -days "$DAYS" -in "$d/cert.csr" -CA "$TMP/ca/ca.pem" -CAkey "$TMP/ca/ca.key" \
    -CAserial "$TMP/ca/ca.srl" -CAcreateserial -out "$d/cert.pem"
  rm -f "$d/cert.csr"
  chmod 600 "$d/key.pem"
  subject="$(openssl x509 -in "$d/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  pub_xml="" sub_xml=""
  [ -n "$pubs" ] && pub_xml="<publish><topics>$(topics_xml "$pubs")</topics></publish>"
  [ -n "$subs" ] && sub_xml="<subscribe><topics>$(topics_xml "$subs")</topics></subscribe>"
  cat > "$d/permissions.xml" <<PERM
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$NOT_BEFORE</not_before>
        <not_after>$NOT_AFTER</not_after>
      </validity>
      <allow_rule>
        $ALL_DOMAINS
        $pub_xml
        $sub_xml
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
PERM
  sign "$d/permissions.xml" "$d/permissions.p7s"
done
chmod 600 "$TMP/ca/ca.key"
rm -f "$TMP/openssl.err"

# Move into place (replacing an older set).
if [ -e "$OUT" ]; then
  OLD="$PARENT/.security-old.$$"
  mv "$OUT" "$OLD"
  mv "$TMP" "$OUT"
  rm -rf "$OLD"
else
  mv "$TMP" "$OUT"
fi
trap - EXIT
echo "make-security.sh: CA, governance and ${#RULES[@]} identities in $OUT"
