#!/usr/bin/env bash
# Makes the DDS Security files of a termes fleet (issue 7): one ECDSA P-256
# CA (identity CA and permissions CA at once), one identity per participant
# (world, coordinator, observer, and one per agent process, naming the
# robots it owns), the signed governance and each participant's signed
# permissions. See deploy/security/README.md.
#
#   make-certs.sh [DIR] [--robots N] [--agents A] [--ca DIR2] [--days D]
#
# DIR (default deploy/security/out) receives:
#   ca.pem, ca.key               the CA (keep ca.key offline in a real fleet)
#   governance.xml, .p7s         the domain rules, signed by the CA
#   <who>/cert.pem, key.pem      the identity of one participant
#   <who>/permissions.xml, .p7s  what it may publish and subscribe, signed
# where <who> is world, coordinator, observer, and agent-F-L for an agent
# process that runs robots F..L. N robots go to A agents the way
# `termes launch --robots N --agents A` splits them (A = 0: one per robot,
# at most 8). --ca DIR2 signs with the CA already in DIR2 instead of making
# one (to add identities to a fleet). Needs openssl.
set -euo pipefail

dir="" robots=8 agents=0 ca_from="" days=3650
while [ $# -gt 0 ]; do
  case "$1" in
    --robots) robots="$2"; shift 2 ;;
    --agents) agents="$2"; shift 2 ;;
    --ca) ca_from="$2"; shift 2 ;;
    --days) days="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    -*) echo "make-certs.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$dir" ] || { echo "make-certs.sh: one DIR only" >&2; exit 2; }; dir="$1"; shift ;;
  esac
done
[ -n "$dir" ] || dir="$(cd "$(dirname "$0")" && pwd)/out"
case "$robots$agents$days" in *[!0-9]*) echo "make-certs.sh: numbers only" >&2; exit 2 ;; esac
[ "$robots" -ge 1 ] || { echo "make-certs.sh: --robots must be at least 1" >&2; exit 2; }
command -v openssl >/dev/null || { echo "make-certs.sh: openssl is not installed" >&2; exit 2; }
if [ "$agents" -eq 0 ]; then agents=$(( robots < 8 ? robots : 8 )); fi
if [ "$agents" -gt "$robots" ]; then agents=$robots; fi

mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"
umask 077  # private keys readable by their owner only

if [ -n "$ca_from" ]; then
  cp "$ca_from/ca.pem" "$ca_from/ca.key" "$dir/" 2>/dev/null || [ "$ca_from" -ef "$dir" ] ||
    { echo "make-certs.sh: no ca.pem and ca.key in $ca_from" >&2; exit 2; }
else
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/ca.key"
  openssl req -x509 -new -sha256 -key "$dir/ca.key" -subj "/CN=termes-fleet-ca" -days "$days" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$dir/ca.pem" 2>/dev/null
fi
chmod 644 "$dir/ca.pem"

# Signs $1 (an XML file) with the CA into $1 minus .xml plus .p7s, as the
# DDS Security spec wants: S/MIME, clear text, the CA's certificate included.
sign() {
  openssl smime -sign -in "$1" -text -out "${1%.xml}.p7s" -signer "$dir/ca.pem" -inkey "$dir/ca.key"
  chmod 644 "$1" "${1%.xml}.p7s"
}

cat > "$dir/governance.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<!-- termes fleet governance: only authenticated participants whose
     permissions grant the domain may join; discovery, liveliness, every
     RTPS message, and every topic's data and metadata are encrypted and
     access-controlled. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_domain_governance.xsd">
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
sign "$dir/governance.xml"

not_before=$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')
not_after=$(date -u +%Y-%m-%dT%H:%M:%S -d "+$days days")

# topics TOPIC... as <topic> elements
topics() { for t in "$@"; do printf '<topic>rt/termes/%s</topic>' "$t"; done; }

# identity WHO PUBLISH_XML SUBSCRIBE_XML: key, certificate and permissions.
identity() {
  local who="$1" publish="$2" subscribe="$3" d="$dir/$1"
  mkdir -p "$d"
  openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem"
  openssl req -new -sha256 -key "$d/key.pem" -subj "/CN=termes-$who" -out "$d/cert.csr"
  openssl x509 -req -sha256 -in "$d/cert.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca.key" \
    -CAcreateserial -days "$days" -out "$d/cert.pem" 2>/dev/null
  rm -f "$d/cert.csr"
  chmod 644 "$d/cert.pem"
  cat > "$d/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="termes-$who">
      <subject_name>CN=termes-$who</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
$publish
$subscribe
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$d/permissions.xml"
}

# Any partition: the fleet's own (--partition, or none) and the robots'.
any='<partitions><partition>*</partition></partitions>'
sub_all="        <subscribe><topics><topic>rt/termes/*</topic></topics>$any</subscribe>"

identity world "        <publish><topics>$(topics world_state)</topics>$any</publish>" "$sub_all"
identity coordinator \
  "        <publish><topics>$(topics assignment build_progress coordinator_presence)</topics>$any</publish>" \
  "$sub_all"
# A dashboard (termes launch's progress line): reads progress and the world, writes nothing.
identity observer "" \
  "        <subscribe><topics>$(topics build_progress world_state)</topics>$any</subscribe>"

# Agents: a robot's state and results travel in the robot's own partition,
# robot/N (or P/robot/N under --partition P); the grant names exactly the
# partitions of the robots the agent owns, so no other participant's writer
# can be matched in them (see idl/include/termes/dds/Participant.hpp).
next=0
for ((a = 0; a < agents; ++a)); do
  count=$(( robots / agents + (a < robots % agents ? 1 : 0) ))
  first=$next last=$(( next + count - 1 ))
  parts=""
  for ((r = first; r <= last; ++r)); do
    parts+="<partition>robot/$r</partition><partition>*/robot/$r</partition>"
  done
  identity "agent-$first-$last" \
    "        <publish><topics>$(topics robot_state action_result)</topics><partitions>$parts</partitions></publish>" \
    "        <subscribe><topics>$(topics assignment world_state)</topics>$any</subscribe>"
  next=$(( last + 1 ))
done
rm -f "$dir/ca.srl"
echo "make-certs.sh: $dir: CA, world, coordinator, observer and $agents agent identities for $robots robots" >&2
