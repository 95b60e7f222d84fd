#!/usr/bin/env bash
# Generates a test DDS Security setup for ClickGo with openssl: one CA (identity and
# permissions CA), signed governance and permissions, and one directory per identity holding
# the six files NodeOptions.security_dir / --security DIR expects (docs/SECURITY.md).
#
#   scripts/dds-certs.sh OUT_DIR [ROLE:NAME ...]      (default: agent:agent console:console)
#
# ROLE is agent or console: an agent may publish the robot's streams and subscribe to the
# commands, a console the reverse. For tests and trials only: keys are unencrypted.
set -euo pipefail

usage() { echo "usage: $0 OUT_DIR [agent:NAME|console:NAME ...]" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
out="$1"; shift
identities=("$@")
[[ ${#identities[@]} -gt 0 ]] || identities=(agent:agent console:console)
command -v openssl >/dev/null || { echo "$0: openssl is needed (apt-get install openssl)" >&2; exit 1; }

mkdir -p "$out/ca"
ca="$out/ca"
openssl ecparam -name prime256v1 -out "$ca/ecparam.pem"
cat > "$ca/ca.cnf" <<CNF
[ req ]
prompt = no
distinguished_name = dn
x509_extensions = v3_ca
[ dn ]
O = ClickGo
CN = ClickGo Test CA
[ v3_ca ]
basicConstraints = critical, CA:true
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[ ca ]
default_ca = clickgo_ca
[ clickgo_ca ]
dir = $ca
database = \$dir/index.txt
new_certs_dir = \$dir
serial = \$dir/serial
certificate = \$dir/ca_cert.pem
private_key = \$dir/ca_key.pem
default_md = sha256
policy = any
copy_extensions = none
unique_subject = no
[ any ]
O = optional
CN = supplied
CNF
: > "$ca/index.txt"
echo 01 > "$ca/serial"
openssl req -nodes -x509 -days 3650 -newkey ec:"$ca/ecparam.pem" -config "$ca/ca.cnf" \
  -keyout "$ca/ca_key.pem" -out "$ca/ca_cert.pem" 2>/dev/null

cat > "$ca/governance.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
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
XML

agent_pub="robots video robot_description odometry scan nav_status path heartbeat"
agent_sub="cmd_velocity cmd_goal cmd_control heartbeat"
topics_xml() {  # list of topic short names -> <topic> elements
  local t; for t in $1; do printf '<topic>clickgo/%s</topic>' "$t"; done
}
# Criteria for both the default partition (clickgo/robots) and the robot partitions.
criteria() {  # $1 = publish|subscribe, $2 = topics
  printf '<%s><topics>%s</topics></%s>' "$1" "$(topics_xml "$2")" "$1"
  printf '<%s><topics>%s</topics><partitions><partition>robot.*</partition></partitions></%s>' \
    "$1" "$(topics_xml "$2")" "$1"
}

grants=""
for entry in "${identities[@]}"; do
  role="${entry%%:*}"; name="${entry#*:}"
  [[ "$role" == agent || "$role" == console ]] || usage
  [[ "$name" =~ ^[A-Za-z0-9_-]+$ ]] || { echo "$0: bad identity name '$name'" >&2; exit 2; }
  dir="$out/$name"
  mkdir -p "$dir"
  openssl req -nodes -new -newkey ec:"$ca/ecparam.pem" -subj "/O=ClickGo/CN=$name" \
    -keyout "$dir/key.pem" -out "$dir/req.pem" 2>/dev/null
  openssl ca -batch -config "$ca/ca.cnf" -days 3650 -in "$dir/req.pem" -out "$dir/cert.pem" \
    -notext 2>/dev/null
  rm -f "$dir/req.pem"
  # Must equal the RFC 2253 form of the certificate's subject, field for field.
  subject="$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  if [[ "$role" == agent ]]; then pub="$agent_pub"; sub="$agent_sub"; else pub="$agent_sub"; sub="$agent_pub"; fi
  grants+="
    <grant name=\"$name\">
      <subject_name>$subject</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2045-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        $(criteria publish "$pub")
        $(criteria subscribe "$sub")
      </allow_rule>
      <default>DENY</default>
    </grant>"
done

cat > "$ca/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>$grants
  </permissions>
</dds>
XML

openssl smime -sign -in "$ca/governance.xml" -text -out "$ca/governance.p7s" \
  -signer "$ca/ca_cert.pem" -inkey "$ca/ca_key.pem"
openssl smime -sign -in "$ca/permissions.xml" -text -out "$ca/permissions.p7s" \
  -signer "$ca/ca_cert.pem" -inkey "$ca/ca_key.pem"

for entry in "${identities[@]}"; do
  dir="$out/${entry#*:}"
  cp "$ca/ca_cert.pem" "$dir/identity_ca.pem"
  cp "$ca/ca_cert.pem" "$dir/permissions_ca.pem"
  cp "$ca/governance.p7s" "$ca/permissions.p7s" "$dir/"
  chmod 600 "$dir/key.pem"
  echo "$dir"
done
