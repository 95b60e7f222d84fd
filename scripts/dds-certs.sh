#!/usr/bin/env bash
# Generates a test DDS Security setup for ClickGo with openssl: one CA (identity and
# permissions CA), a signed governance document, and one directory per identity holding the
# six files NodeOptions.security_dir / --security DIR expects (docs/SECURITY.md), with a
# permissions document that grants that identity only.
#
#   scripts/dds-certs.sh OUT_DIR [IDENTITY ...]   (default: agent:agent console:console=agent)
#
# IDENTITY is one of
#   agent:ROBOT_ID              the robot ROBOT_ID (certificate CN = ROBOT_ID, directory
#                               OUT_DIR/ROBOT_ID): announces itself on clickgo/robots and
#                               publishes its streams / reads commands in robot.ROBOT_ID only
#   console:NAME=ID1,ID2,...    a console (CN = NAME, directory OUT_DIR/NAME) that may watch
#                               and drive exactly the robots ID1, ID2, ...
#   console:NAME                a console granted robot.* (every robot of this CA): trials only
#
# Everything is written with umask 077: directories 700, every file (keys, certificates,
# signed documents) 600. For tests and trials only: keys are unencrypted.
set -euo pipefail
umask 077

prog="$(basename "$0")"
usage() {
  echo "usage: $prog OUT_DIR [agent:ROBOT_ID | console:NAME=ROBOT_ID,... | console:NAME ...]" >&2
  exit 2
}
bad() { echo "$prog: $*" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
out="$1"; shift
[[ -n "$out" ]] || usage
identities=("$@")
[[ ${#identities[@]} -gt 0 ]] || identities=(agent:agent console:console=agent)

# Names and robot ids: what clickgo::transport::Node accepts as a robot id (it becomes the
# partition robot.<id>; no fnmatch wildcard can get in), at most 64 characters (also the
# X.509 upper bound of a CN).
id_re='^[A-Za-z0-9_-]{1,64}$'

# Parse and validate everything before writing anything.
roles=(); names=(); grants_of=()
declare -A seen=()
for entry in "${identities[@]}"; do
  [[ "$entry" == *:* ]] || bad "bad identity '$entry': expected agent:ROBOT_ID or console:NAME[=ROBOT_ID,...]"
  role="${entry%%:*}"; rest="${entry#*:}"
  case "$role" in
    agent)
      [[ "$rest" != *=* ]] || bad "bad identity '$entry': an agent is granted its own robot id only (agent:ROBOT_ID)"
      [[ "$rest" =~ $id_re ]] || bad "bad robot id '$rest' in '$entry': 1 to 64 characters of [A-Za-z0-9_-]"
      name="$rest"; robots="$rest"
      ;;
    console)
      name="${rest%%=*}"
      [[ "$name" =~ $id_re ]] || bad "bad console name '$name' in '$entry': 1 to 64 characters of [A-Za-z0-9_-]"
      if [[ "$rest" == *=* ]]; then
        list="${rest#*=}"
        [[ -n "$list" && "$list" != ,* && "$list" != *, && "$list" != *,,* ]] ||
          bad "bad robot list '$list' in '$entry': comma-separated robot ids, none empty"
        IFS=, read -r -a ids <<< "$list"
        for id in "${ids[@]}"; do
          [[ "$id" =~ $id_re ]] || bad "bad robot id '$id' in '$entry': 1 to 64 characters of [A-Za-z0-9_-]"
        done
        robots="${ids[*]}"
      else
        robots="*"
      fi
      ;;
    *) bad "bad role '$role' in '$entry': agent or console" ;;
  esac
  [[ "$name" != ca ]] || bad "'ca' is reserved (OUT_DIR/ca holds the CA)"
  [[ -z "${seen[$name]:-}" ]] || bad "identity name '$name' given twice (one directory and one certificate CN per name)"
  seen[$name]=1
  roles+=("$role"); names+=("$name"); grants_of+=("$robots")
done
command -v openssl >/dev/null || { echo "$prog: openssl is needed (apt-get install openssl)" >&2; exit 1; }

for i in "${!names[@]}"; do
  if [[ "${roles[$i]}" == console && "${grants_of[$i]}" == "*" ]]; then
    echo "$prog: warning: console '${names[$i]}' has no robot list: it is granted robot.* and" \
         "may drive every robot of this CA (use console:${names[$i]}=ROBOT_ID,... to narrow it)" >&2
  fi
done

mkdir -p "$out/ca"
chmod 700 "$out" "$out/ca"
ca="$out/ca"
# Files written below are removed first, so an earlier run's looser modes cannot survive.
rm -f "$ca/ca_key.pem" "$ca/ca_cert.pem" "$ca"/*.xml "$ca"/*.p7s "$ca"/*.pem "$ca/index.txt"* \
  "$ca/serial"*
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
# digitalSignature: Fast DDS verifies the S/MIME signature of the documents with this key.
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
chmod 600 "$ca/ca_key.pem"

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
openssl smime -sign -in "$ca/governance.xml" -text -out "$ca/governance.p7s" \
  -signer "$ca/ca_cert.pem" -inkey "$ca/ca_key.pem"

streams="video robot_description odometry scan nav_status path"
commands="cmd_velocity cmd_goal cmd_control link_report"
topics_xml() {  # list of topic short names -> <topic> elements
  local t; for t in $1; do printf '<topic>clickgo/%s</topic>' "$t"; done
}
partitions_xml() {  # list of robot ids (or *) -> <partition>robot.ID</partition> elements
  local r ids; read -r -a ids <<< "$1"  # read, not $1 unquoted: no pathname expansion of *
  for r in "${ids[@]}"; do printf '<partition>robot.%s</partition>' "$r"; done
}
criteria() {  # $1 = publish|subscribe, $2 = topics, $3 = robot ids (empty: default partition)
  local parts=""
  [[ -z "$3" ]] || parts="<partitions>$(partitions_xml "$3")</partitions>"
  printf '<%s><topics>%s</topics>%s</%s>' "$1" "$(topics_xml "$2")" "$parts" "$1"
}
# Fast DDS 2.9 checks an endpoint against the first allow_rule naming its topic, and checks
# its partition against the partitions of every criteria of that rule. So each rule holds
# one partition set, and a topic appears in one rule per direction: clickgo/robots (default
# partition) in the first rule, the per-robot topics in the second.
allow_rules() {  # $1 = agent|console, $2 = robot ids
  local domains='<domains><id_range><min>0</min><max>232</max></id_range></domains>'
  local pub sub
  if [[ "$1" == agent ]]; then
    # An agent also reads clickgo/robots: it refuses to start when another agent already
    # announces its robot id.
    pub="$(criteria publish robots "")"; sub="$(criteria subscribe robots "")"
  else
    pub=""; sub="$(criteria subscribe robots "")"
  fi
  printf '<allow_rule>\n        %s\n        %s%s\n      </allow_rule>\n      ' "$domains" "$pub" "$sub"
  if [[ "$1" == agent ]]; then
    pub="$(criteria publish "$streams heartbeat" "$2")"; sub="$(criteria subscribe "$commands heartbeat" "$2")"
  else
    pub="$(criteria publish "$commands heartbeat" "$2")"; sub="$(criteria subscribe "$streams heartbeat" "$2")"
  fi
  printf '<allow_rule>\n        %s\n        %s\n        %s\n      </allow_rule>' "$domains" "$pub" "$sub"
}

for i in "${!names[@]}"; do
  role="${roles[$i]}"; name="${names[$i]}"; robots="${grants_of[$i]}"
  dir="$out/$name"
  mkdir -p "$dir"
  chmod 700 "$dir"
  rm -f "$dir/key.pem" "$dir/req.pem" "$dir/cert.pem" "$dir/identity_ca.pem" \
    "$dir/permissions_ca.pem" "$dir/governance.p7s" "$dir/permissions.p7s"
  openssl req -nodes -new -newkey ec:"$ca/ecparam.pem" -subj "/O=ClickGo/CN=$name" \
    -keyout "$dir/key.pem" -out "$dir/req.pem" 2>/dev/null
  chmod 600 "$dir/key.pem"
  openssl ca -batch -config "$ca/ca.cnf" -days 3650 -in "$dir/req.pem" -out "$dir/cert.pem" \
    -notext 2>/dev/null
  rm -f "$dir/req.pem"
  # Must equal the RFC 2253 form of the certificate's subject, field for field.
  subject="$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  cat > "$ca/permissions_$name.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2045-01-01T00:00:00</not_after></validity>
      $(allow_rules "$role" "$robots")
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  openssl smime -sign -in "$ca/permissions_$name.xml" -text -out "$dir/permissions.p7s" \
    -signer "$ca/ca_cert.pem" -inkey "$ca/ca_key.pem"
  cp "$ca/ca_cert.pem" "$dir/identity_ca.pem"
  cp "$ca/ca_cert.pem" "$dir/permissions_ca.pem"
  cp "$ca/governance.p7s" "$dir/"
  chmod 600 "$dir"/*
  echo "$dir"
done
chmod 600 "$ca"/*
