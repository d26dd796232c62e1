#!/usr/bin/env bash
# A development PKI for cfsnav's DDS Security (transport.security), made with openssl:
#
#   deploy/make-certs.sh [--out DIR] [--actors N] [--days D] [--domains MIN-MAX] [--owner UID:GID]
#
#   DIR/ca.pem, ca.key          the CA that signs identities and the two kinds of documents
#   DIR/governance.p7s          the domain's rules, signed: only authenticated participants join;
#                               discovery, liveliness and every sample encrypted (AES-GCM),
#                               submessages signed; every topic's readers and writers checked
#   DIR/learner/                cert.pem, key.pem, permissions.p7s: may publish <prefix>/policy,
#                               subscribe <prefix>/transitions (every actor's partition) and
#                               <prefix>/actor_status
#   DIR/actor-<i>/, i < N       may publish <prefix>/transitions in partition actor-<i> only
#                               and <prefix>/actor_status, subscribe <prefix>/policy; nothing else
#
# Defaults: DIR certs, N 4, D 365, domains 0-230. The keys are EC P-256, unencrypted and readable
# by the owner only: a development PKI. --owner (as root) gives the files to that user, as the
# containers' user (10001:10001) needs them for deploy/docker-compose.secure.yml. For a real deployment keep ca.key off the training hosts
# and give each host only its own identity directory (README, "Running securely across hosts").
set -euo pipefail

out=certs actors=4 days=365 domains=0-230 owner=
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --actors) actors=$2; shift 2 ;;
    --days) days=$2; shift 2 ;;
    --owner) owner=$2; shift 2 ;;
    --domains) domains=$2; shift 2 ;;
    -h|--help) sed -n '2,20p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "make-certs.sh: unknown argument \"$1\" (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$actors" =~ ^[0-9]+$ ]] || { echo "make-certs.sh: --actors \"$actors\": must be a number" >&2; exit 2; }
[[ "$days" =~ ^[1-9][0-9]*$ ]] || { echo "make-certs.sh: --days \"$days\": must be a positive number" >&2; exit 2; }
[[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || { echo "make-certs.sh: --domains \"$domains\": must be MIN-MAX" >&2; exit 2; }
domain_min=${BASH_REMATCH[1]} domain_max=${BASH_REMATCH[2]}
[[ -z "$owner" || "$owner" =~ ^[0-9]+:[0-9]+$ ]] || { echo "make-certs.sh: --owner \"$owner\": must be UID:GID" >&2; exit 2; }
command -v openssl >/dev/null || { echo "make-certs.sh: openssl is not installed (apt-get install openssl)" >&2; exit 1; }

umask 077
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
not_before=$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)  # hosts whose clocks differ a little
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }
sign() { openssl smime -sign -text -in "$1" -out "$2" -signer "$out/ca.pem" -inkey "$out/ca.key"; }

echo "make-certs.sh: CA in $out/ca.pem"
key "$out/ca.key"
openssl req -x509 -new -key "$out/ca.key" -subj "/O=cfsnav/CN=cfsnav development CA" -days "$days" \
  -out "$out/ca.pem" 2>/dev/null

cat > "$work/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>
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
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign "$work/governance.xml" "$out/governance.p7s"

# criteria publish|subscribe TOPIC[:PARTITION]...: one element per topic; with a partition, only
# that partition (wildcards allowed), else only the default one.
criteria() {
  local kind=$1 t
  shift
  for t in "$@"; do
    printf '<%s><topics><topic>*/%s</topic></topics>' "$kind" "${t%%:*}"
    [[ "$t" == *:* ]] && printf '<partitions><partition>%s</partition></partitions>' "${t#*:}"
    printf '</%s>' "$kind"
  done
}

# identity NAME PUBLISH SUBSCRIBE: a key, a certificate of the CA and signed permissions.
identity() {
  local name=$1 publish=$2 subscribe=$3 dir="$out/$1"
  mkdir -p "$dir"
  key "$dir/key.pem"
  openssl req -new -key "$dir/key.pem" -subj "/O=cfsnav/CN=$name" -out "$work/$name.csr" 2>/dev/null
  openssl x509 -req -in "$work/$name.csr" -CA "$out/ca.pem" -CAkey "$out/ca.key" -CAcreateserial \
    -CAserial "$work/ca.srl" -days "$days" -out "$dir/cert.pem" 2>/dev/null
  local subject rules=""
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  rules+=$(criteria publish $publish)
  rules+=$(criteria subscribe $subscribe)
  cat > "$work/$name.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>
        $rules
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$work/$name.xml" "$dir/permissions.p7s"
  echo "make-certs.sh: identity $name in $dir ($subject)"
}

# Transitions travel in a partition per actor (common/dds/topics.h, ActorPartition): an actor may
# write only its own, so no identity can publish as another actor.
identity learner "policy" "transitions:actor-* actor_status"
for ((i = 0; i < actors; i++)); do
  identity "actor-$i" "transitions:actor-$i actor_status" "policy"
done
chmod -R go-rwx "$out"
if [ -n "$owner" ]; then chown -R "$owner" "$out"; fi
echo "make-certs.sh: done; use it with --set transport.security.enabled=true --set transport.security.certs_dir=$out"
