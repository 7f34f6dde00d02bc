#!/usr/bin/env bash
# Makes the DDS Security PKI of an AAM-VDT site (docs/DEPLOYMENT.md, "PKI"):
#   - an identity CA and a SEPARATE permissions CA (Fast DDS 2.9.1 accepts permissions signed by any
#     certificate of the identity CA when one CA signs both: a participant could grant itself anything);
#   - one ECDSA P-256 key and certificate per service and host (CN=<service>.<host>, O=AAM-VDT);
#   - governance documents (authentication only; + payload encryption; + submessage encryption), signed by the
#     permissions CA with S/MIME;
#   - one permissions document per identity (least privilege: deploy/pki/grants.txt), signed the same way;
#   - secure_profiles.xml: a Fast DDS participant profile per identity, vdt.secure.<service>.<host>.
# Usage: make-pki.sh OUT_DIR [--transport localhost|site] [--governance auth|payload|submessage]
#                            [--identities FILE] [--grants FILE] [--days N]
# Keys are written with mode 600 and the directory with 700. Running it again into the same OUT_DIR fails:
# a PKI is made once (remove the directory to start again).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out=""
transport=localhost
governance=submessage
identities="$here/identities.txt"
grants="$here/grants.txt"
days=3650
while [ $# -gt 0 ]; do
  case "$1" in
    --transport) transport="$2"; shift 2 ;;
    --governance) governance="$2"; shift 2 ;;
    --identities) identities="$2"; shift 2 ;;
    --grants) grants="$2"; shift 2 ;;
    --days) days="$2"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    -*) echo "make-pki: unknown option $1" >&2; exit 64 ;;
    *) out="$1"; shift ;;
  esac
done
[ -n "$out" ] || { echo "make-pki: give the output directory (make-pki.sh OUT_DIR)" >&2; exit 64; }
case "$transport" in localhost|site) ;; *) echo "make-pki: --transport is localhost or site" >&2; exit 64 ;; esac
case "$governance" in auth|payload|submessage) ;; *) echo "make-pki: --governance is auth, payload or submessage" >&2; exit 64 ;; esac
[ -f "$identities" ] || { echo "make-pki: identities file $identities does not exist" >&2; exit 66; }
[ -f "$grants" ] || { echo "make-pki: grants file $grants does not exist" >&2; exit 66; }
[ -e "$out" ] && { echo "make-pki: $out exists already; a PKI is made once (remove it to start again)" >&2; exit 73; }
command -v openssl >/dev/null || { echo "make-pki: openssl is not installed" >&2; exit 69; }

umask 077
mkdir -p "$out"
out="$(cd "$out" && pwd)"
work="$out/.ca"
mkdir -p "$work"
openssl ecparam -name prime256v1 -out "$work/ecparam.pem" 2>/dev/null

make_ca() {  # name CN
  local name="$1" cn="$2" dir="$work/$1"
  mkdir -p "$dir"
  : >"$dir/index.txt"
  echo 1000 >"$dir/serial"
  cat >"$dir/ca.cnf" <<CNF
[ ca ]
default_ca = CA_default
[ CA_default ]
dir = $dir
database = $dir/index.txt
serial = $dir/serial
new_certs_dir = $dir
certificate = $out/$name.pem
private_key = $out/$name.key
default_md = sha256
default_days = $days
policy = policy_any
copy_extensions = none
unique_subject = no
[ policy_any ]
countryName = optional
organizationName = supplied
commonName = supplied
[ req ]
distinguished_name = dn
prompt = no
x509_extensions = ca_ext
[ dn ]
O = AAM-VDT
CN = $cn
[ ca_ext ]
# No keyUsage restriction: the permissions CA also signs the S/MIME documents itself.
basicConstraints = critical, CA:true
subjectKeyIdentifier = hash
[ leaf_ext ]
basicConstraints = critical, CA:false
keyUsage = critical, digitalSignature, keyAgreement
CNF
  openssl req -nodes -x509 -days "$days" -newkey "ec:$work/ecparam.pem" -keyout "$out/$name.key" \
    -out "$out/$name.pem" -config "$dir/ca.cnf" 2>/dev/null
}
make_ca identity_ca "AAM-VDT Identity CA"
make_ca permissions_ca "AAM-VDT Permissions CA"

topic_list() {  # "a,b,c" -> <topic> lines
  local IFS=','
  for t in $1; do [ -n "$t" ] && printf '              <topic>%s</topic>\n' "$t"; done
}

# Governance: every vdt topic needs an authenticated participant with a grant to read or write it.
# No XML comments in the signed documents: Cyclone DDS 0.10's parser refuses them. Domains 0..230: Cyclone
# refuses larger ids, in its own documents and in those of the participants it meets.
write_governance() {  # file kind max_domain
  local file="$1" kind="$2" maxdom="$3" data=NONE meta=NONE rtps=NONE disc=NONE live=NONE
  case "$kind" in
    payload) data=ENCRYPT ;;
    submessage) data=ENCRYPT; meta=ENCRYPT; disc=ENCRYPT; live=ENCRYPT ;;
  esac
  cat >"$file" <<GOV
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>$maxdom</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$disc</discovery_protection_kind>
      <liveliness_protection_kind>$live</liveliness_protection_kind>
      <rtps_protection_kind>$rtps</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>$( [ "$disc" = NONE ] && echo false || echo true )</enable_discovery_protection>
          <enable_liveliness_protection>$( [ "$live" = NONE ] && echo false || echo true )</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$meta</metadata_protection_kind>
          <data_protection_kind>$data</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
GOV
}

sign() {  # in out
  openssl smime -sign -in "$1" -text -out "$2" -signer "$out/permissions_ca.pem" -inkey "$out/permissions_ca.key"
}

for kind in auth payload submessage; do
  write_governance "$work/governance_$kind.xml" "$kind" 230
  sign "$work/governance_$kind.xml" "$out/governance_$kind.p7s"
done
cp "$out/governance_$governance.p7s" "$out/governance.p7s"

subject_of() { openssl x509 -noout -subject -nameopt RFC2253 -in "$1" | sed 's/^subject=//'; }

# One grant per identity: the role's publish and subscribe lists from grants.txt.
write_permissions() {  # file subject role max_domain
  local file="$1" subject="$2" role="$3" maxdom="$4" line pub sub
  line="$(grep -E "^$role[[:space:]]" "$grants" || true)"
  [ -n "$line" ] || { echo "make-pki: role $role has no line in $grants" >&2; exit 65; }
  pub="$(echo "$line" | awk '{print $2}')"; sub="$(echo "$line" | awk '{print $3}')"
  [ "$pub" = "-" ] && pub=""
  [ "$sub" = "-" ] && sub=""
  {
    cat <<PERM
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <permissions>
    <grant name="$role">
      <subject_name>$subject</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2035-12-31T23:59:59</not_after></validity>
PERM
    if [ -n "$pub" ] || [ -n "$sub" ]; then
      echo "      <allow_rule>"
      echo "        <domains><id_range><min>0</min><max>$maxdom</max></id_range></domains>"
      if [ -n "$pub" ]; then
        echo "        <publish>"; echo "          <topics>"; topic_list "$pub" | sed 's/^  //'; echo "          </topics>"; echo "        </publish>"
      fi
      if [ -n "$sub" ]; then
        echo "        <subscribe>"; echo "          <topics>"; topic_list "$sub" | sed 's/^  //'; echo "          </topics>"; echo "        </subscribe>"
      fi
      echo "      </allow_rule>"
    fi
    cat <<PERM
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
PERM
  } >"$file"
}

transport_xml() {
  local meta peers
  if [ "$transport" = localhost ]; then
    meta='<locator><udpv4><address>127.0.0.1</address></udpv4></locator>'
    peers='            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>'
  else
    meta='<locator/>'  # announced once per whitelisted local interface: the host's own site address
    peers="$(for a in $site_addresses; do echo "            <locator><udpv4><address>$a</address></udpv4></locator>"; done)"
  fi
  cat <<TX
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>vdt_secure_udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>$meta</metatrafficUnicastLocatorList>
          <initialPeersList>
$peers
          </initialPeersList>
        </builtin>
TX
}

# The site's addresses for --transport site, from config/dds/site.xml's whitelist (installed or in the tree).
site_xml="$here/../dds/site.xml"
[ -f "$site_xml" ] || site_xml="$here/../../config/dds/site.xml"
site_addresses=""
if [ "$transport" = site ]; then
  [ -f "$site_xml" ] || { echo "make-pki: --transport site needs site.xml (not found beside $here)" >&2; exit 66; }
  site_addresses="$(sed -n '/<interfaceWhiteList>/,/<\/interfaceWhiteList>/s/.*<address>\(.*\)<\/address>.*/\1/p' "$site_xml")"
fi

profiles="$out/secure_profiles.xml"
{
  echo '<?xml version="1.0" encoding="UTF-8" ?>'
  echo "<!-- Made by deploy/pki/make-pki.sh ($transport transport, governance $governance): one profile per identity."
  echo "     VDT_DDS_PROFILES=$profiles VDT_DDS_PROFILE=vdt.secure.<service>.<host> -->"
  echo '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">'
  echo '  <profiles>'
  echo '    <transport_descriptors>'
  echo '      <transport_descriptor>'
  echo '        <transport_id>vdt_secure_udp</transport_id>'
  echo '        <type>UDPv4</type>'
  echo '        <maxInitialPeersRange>64</maxInitialPeersRange>'
  echo '        <sendBufferSize>4194304</sendBufferSize>'
  echo '        <receiveBufferSize>4194304</receiveBufferSize>'
  echo '        <interfaceWhiteList>'
  if [ "$transport" = localhost ]; then echo '          <address>127.0.0.1</address>'; else
    for a in $site_addresses; do echo "          <address>$a</address>"; done; fi
  echo '        </interfaceWhiteList>'
  echo '      </transport_descriptor>'
  echo '    </transport_descriptors>'
} >"$profiles"

count=0
while read -r service host role; do
  [[ -z "${service:-}" || "$service" == \#* ]] && continue
  id="$service.$host"
  dir="$out/$id"
  mkdir -p "$dir"
  cn="$id"
  # A Cyclone DDS participant authenticates with Fast DDS 2.9.1 only when it starts the handshake, that is when
  # its security-adjusted GUID prefix (0x80 | SHA-256(subject DER) >> 1) is the lower: choose its CN so that
  # the hash starts with 0x00 or 0x01 (deployment notes: Fast DDS always proposes MODP-2048, Cyclone fails it).
  if [[ "$service" == cyclone* ]]; then
    cn="$(python3 - "$id" <<'PY'
import hashlib, sys
from cryptography import x509
from cryptography.x509.oid import NameOID
base = sys.argv[1]
for i in range(100000):
    cn = base if i == 0 else f"{base}-{i}"
    name = x509.Name([x509.NameAttribute(NameOID.ORGANIZATION_NAME, "AAM-VDT"), x509.NameAttribute(NameOID.COMMON_NAME, cn)])
    if hashlib.sha256(name.public_bytes()).digest()[0] <= 1:
        print(cn)
        break
PY
)"
    [ -n "$cn" ] || { echo "make-pki: no low-GUID common name found for $id (python3-cryptography needed)" >&2; exit 70; }
  fi
  openssl req -nodes -new -newkey "ec:$work/ecparam.pem" -keyout "$dir/key.pem" -out "$work/$id.csr" \
    -subj "/O=AAM-VDT/CN=$cn" 2>/dev/null
  openssl ca -batch -config "$work/identity_ca/ca.cnf" -extensions leaf_ext -days "$days" -in "$work/$id.csr" \
    -out "$dir/cert.pem" -notext 2>/dev/null
  subject="$(subject_of "$dir/cert.pem")"
  write_permissions "$work/$id.permissions.xml" "$subject" "$role" 230
  sign "$work/$id.permissions.xml" "$dir/permissions.p7s"
  cat >>"$profiles" <<PROF
    <participant profile_name="vdt.secure.$id">
      <rtps>
$(transport_xml)
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_ca</name><value>file://$out/identity_ca.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name><value>file://$dir/cert.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.private_key</name><value>file://$dir/key.pem</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name><value>file://$out/permissions_ca.pem</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.governance</name><value>file://$out/governance.p7s</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions</name><value>file://$dir/permissions.p7s</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
PROF
  count=$((count + 1))
done <"$identities"
printf '  </profiles>\n</dds>\n' >>"$profiles"
chmod 600 "$out"/*.key "$out"/*/key.pem
chmod 644 "$profiles" "$out"/*.pem "$out"/*.p7s "$out"/*/cert.pem "$out"/*/permissions.p7s
echo "make-pki: $count identities in $out (identity CA, permissions CA, governance $governance, $profiles)"
