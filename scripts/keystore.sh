#!/usr/bin/env bash
# Creates or updates an SROS2 keystore for the snn-nav nodes with openssl
# only: what `ros2 security create_keystore DIR`, `create_enclave DIR NAME`
# and `create_permission DIR NAME POLICY` make, with permissions that fit
# the robot's topics (README "Topics", SPEC section 4).
#
#   scripts/keystore.sh DIR                        # enclaves /simulator /brain /reward /scan_to_range /viewer /operator /launcher
#   scripts/keystore.sh DIR --namespace /robot1    # /robot1/simulator, /robot1/brain, ...
#   scripts/keystore.sh DIR --enclave /robot1/brain --enclave /robot1/teleop=operator
#
# Options:
#   --namespace NS       namespace of the default enclaves (default /)
#   --enclave PATH[=ROLE]
#                        create this enclave instead of the defaults (repeat
#                        for several). ROLE is one of simulator, brain,
#                        reward, scan_to_range, viewer, operator, none; without it the role
#                        is the last path component, and a name that is no
#                        role gets the ROS 2 plumbing only (role none).
#   --force              new keys and certificates for the named enclaves
#                        (the CA is always kept once made)
#   --days N             validity of new enclave certificates (default 3650)
#   --not-before T --not-after T
#                        explicit validity of new enclave certificates and
#                        their permission grants, as openssl times
#                        YYYYMMDDHHMMSSZ (UTC)
#   --ca-name CN         common name of a new CA (default sros2testCA)
#
# Layout (as SROS2's):
#   DIR/public/ca.cert.pem               the CA (identity and permissions)
#   DIR/public/identity_ca.cert.pem      -> ca.cert.pem
#   DIR/public/permissions_ca.cert.pem   -> ca.cert.pem
#   DIR/private/ca.key.pem               the CA's key (keep it secret)
#   DIR/private/identity_ca.key.pem      -> ca.key.pem
#   DIR/private/permissions_ca.key.pem   -> ca.key.pem
#   DIR/enclaves/governance.xml, governance.p7s   (signed by the permissions CA)
#   DIR/enclaves/<enclave>/cert.pem, key.pem      (identity, signed by the identity CA)
#   DIR/enclaves/<enclave>/identity_ca.cert.pem   -> DIR/public/identity_ca.cert.pem
#   DIR/enclaves/<enclave>/permissions_ca.cert.pem -> DIR/public/permissions_ca.cert.pem
#   DIR/enclaves/<enclave>/governance.p7s         -> DIR/enclaves/governance.p7s
#   DIR/enclaves/<enclave>/permissions.xml, permissions.p7s (signed by the permissions CA)
#
# Keys are EC prime256v1 (PKCS#8, unencrypted, as SROS2 writes them: the
# nodes read them without a password). Documents are S/MIME signed
# (`openssl smime -sign -text`, multipart/signed with a detached signature),
# the form SROS2 writes and rustdds parses. Re-running keeps the CA and the
# existing enclave keys and certificates (unless --force) and rewrites the
# governance and permission documents.
set -euo pipefail

me=keystore.sh
die() {
  echo "$me: error: $*" >&2
  exit 1
}
note() { echo "$me: $*" >&2; }

usage() {
  sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
  exit "${1:-0}"
}

DIR=""
NAMESPACE="/"
ENCLAVES=()
FORCE=0
DAYS=3650
NOT_BEFORE=""
NOT_AFTER=""
CA_NAME="sros2testCA"
ROLES=(simulator brain reward scan_to_range viewer operator)

while [[ $# -gt 0 ]]; do
  case "$1" in
    -h | --help) usage 0 ;;
    --namespace) [[ $# -ge 2 ]] || die "--namespace needs a value"; NAMESPACE="$2"; shift 2 ;;
    --namespace=*) NAMESPACE="${1#*=}"; shift ;;
    --enclave) [[ $# -ge 2 ]] || die "--enclave needs a value"; ENCLAVES+=("$2"); shift 2 ;;
    --enclave=*) ENCLAVES+=("${1#*=}"); shift ;;
    --force) FORCE=1; shift ;;
    --days) [[ $# -ge 2 ]] || die "--days needs a value"; DAYS="$2"; shift 2 ;;
    --not-before) [[ $# -ge 2 ]] || die "--not-before needs a value"; NOT_BEFORE="$2"; shift 2 ;;
    --not-after) [[ $# -ge 2 ]] || die "--not-after needs a value"; NOT_AFTER="$2"; shift 2 ;;
    --ca-name) [[ $# -ge 2 ]] || die "--ca-name needs a value"; CA_NAME="$2"; shift 2 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *)
      [[ -z $DIR ]] || die "one keystore directory only (got '$DIR' and '$1')"
      DIR="$1"
      shift
      ;;
  esac
done
[[ -n $DIR ]] || { echo "$me: error: no keystore directory given" >&2; usage 2; }

command -v openssl >/dev/null 2>&1 ||
  die "openssl not found on PATH; install it (Debian/Ubuntu: apt-get install openssl)"
[[ $DAYS =~ ^[0-9]+$ && $DAYS -gt 0 ]] || die "--days must be a positive integer, got '$DAYS'"
time_re='^[0-9]{14}Z$'
[[ -z $NOT_BEFORE || $NOT_BEFORE =~ $time_re ]] || die "--not-before must be YYYYMMDDHHMMSSZ, got '$NOT_BEFORE'"
[[ -z $NOT_AFTER || $NOT_AFTER =~ $time_re ]] || die "--not-after must be YYYYMMDDHHMMSSZ, got '$NOT_AFTER'"
[[ -z $NOT_BEFORE && -z $NOT_AFTER || -n $NOT_BEFORE && -n $NOT_AFTER ]] ||
  die "--not-before and --not-after go together"

# ROS 2 names: absolute, components of letters, digits and underscores, not
# starting with a digit.
valid_path() {
  [[ $1 == / ]] && return 0
  [[ $1 =~ ^(/[A-Za-z_][A-Za-z0-9_]*)+$ ]]
}
valid_path "$NAMESPACE" || die "--namespace '$NAMESPACE' is not an absolute ROS 2 namespace (like /robot1)"
NAMESPACE="${NAMESPACE%/}"

if [[ ${#ENCLAVES[@]} -eq 0 ]]; then
  for r in "${ROLES[@]}"; do ENCLAVES+=("$NAMESPACE/$r"); done
  # `snn-nav run`'s own listener (episodes, odometry, weights): a viewer.
  ENCLAVES+=("$NAMESPACE/launcher=viewer")
fi
for e in "${ENCLAVES[@]}"; do
  path="${e%%=*}"
  { valid_path "$path" && [[ $path != / ]]; } ||
    die "enclave '$path' is not an absolute ROS 2 name (like /robot1/brain)"
  if [[ $e == *=* ]]; then
    role="${e#*=}"
    [[ " ${ROLES[*]} none " == *" $role "* ]] || die "enclave '$path': unknown role '$role' (one of: ${ROLES[*]} none)"
  fi
done

# The directory: created if need be, and writable.
if [[ -e $DIR && ! -d $DIR ]]; then
  die "'$DIR' exists and is not a directory"
fi
mkdir -p "$DIR" 2>/dev/null || die "cannot create the keystore directory '$DIR'"
[[ -w $DIR ]] || die "the keystore directory '$DIR' is not writable"
DIR="$(cd "$DIR" && pwd)"
for d in public private enclaves; do
  mkdir -p "$DIR/$d" 2>/dev/null || die "cannot create '$DIR/$d'"
  [[ -w $DIR/$d ]] || die "'$DIR/$d' is not writable"
done
chmod 700 "$DIR/private"

TMP="$(mktemp -d "${TMPDIR:-/tmp}/keystore.XXXXXX")" || die "cannot make a temporary directory"
trap 'rm -rf "$TMP"' EXIT

# Runs openssl quietly; on failure shows its output and what it was doing.
ossl() {
  local what="$1"
  shift
  if ! openssl "$@" >"$TMP/ossl.log" 2>&1; then
    cat "$TMP/ossl.log" >&2
    die "openssl failed: $what"
  fi
}

# openssl ca signs certificates with explicit start and end dates.
cat >"$TMP/ca.cnf" <<EOF
[ ca ]
default_ca = keystore_ca
[ keystore_ca ]
database = $TMP/index.txt
new_certs_dir = $TMP
serial = $TMP/serial
default_md = sha256
policy = policy_cn
unique_subject = no
email_in_dn = no
copy_extensions = none
string_mask = utf8only
[ policy_cn ]
commonName = supplied
[ req ]
distinguished_name = req_dn
string_mask = utf8only
utf8 = yes
[ req_dn ]
[ ext_ca ]
basicConstraints = critical, CA:TRUE, pathlen:1
subjectKeyIdentifier = hash
[ ext_enclave ]
basicConstraints = CA:FALSE
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF

# `date` in openssl form, N days from now (GNU date, else Python).
openssl_time() {
  date -u -d "$1 days" +%Y%m%d%H%M%SZ 2>/dev/null ||
    python3 -c "import datetime,sys; print((datetime.datetime.now(datetime.timezone.utc)+datetime.timedelta(days=int(sys.argv[1]))).strftime('%Y%m%d%H%M%SZ'))" "$1" ||
    die "cannot compute dates (neither GNU date nor python3)"
}
# YYYYMMDDHHMMSSZ -> YYYY-MM-DDTHH:MM:SS (the permissions' xs:dateTime, UTC)
xml_time() {
  local t="$1"
  echo "${t:0:4}-${t:4:2}-${t:6:2}T${t:8:2}:${t:10:2}:${t:12:2}"
}

# sign_cert SUBJECT_CN KEY CERT_OUT EXTENSIONS START END (CA_CERT CA_KEY | selfsign)
sign_cert() {
  local cn="$1" key="$2" out="$3" ext="$4" start="$5" end="$6" cacert="$7" cakey="${8:-}"
  local subj="/CN=${cn//\//\\/}"
  : >"$TMP/index.txt"
  ossl "certificate request for '$cn'" req -new -config "$TMP/ca.cnf" -key "$key" -subj "$subj" -out "$TMP/req.csr"
  if [[ $cacert == selfsign ]]; then
    ossl "self-signed CA certificate '$cn'" ca -batch -config "$TMP/ca.cnf" -selfsign -keyfile "$key" \
      -in "$TMP/req.csr" -out "$out" -notext -extensions "$ext" -startdate "$start" -enddate "$end" \
      -rand_serial -preserveDN
  else
    ossl "certificate for '$cn'" ca -batch -config "$TMP/ca.cnf" -cert "$cacert" -keyfile "$cakey" \
      -in "$TMP/req.csr" -out "$out" -notext -extensions "$ext" -startdate "$start" -enddate "$end" \
      -rand_serial -preserveDN
  fi
}

new_key() {
  ossl "EC key $1" genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 \
    -pkeyopt ec_param_enc:named_curve -out "$1"
  chmod 600 "$1"
}

# smime_sign IN OUT: S/MIME signature by the permissions CA, as SROS2 makes it.
smime_sign() {
  ossl "signing $1" smime -sign -text -in "$1" -out "$2.tmp" \
    -signer "$DIR/public/permissions_ca.cert.pem" -inkey "$DIR/private/permissions_ca.key.pem"
  mv -f "$2.tmp" "$2"
}

# link TARGET NAME: a relative symlink, replacing what is there.
link() {
  ln -sfn "$1" "$2" || die "cannot link '$2' to '$1'"
}

## The CA: one certificate for both roles, as `ros2 security create_keystore`.
if [[ -e $DIR/public/ca.cert.pem || -e $DIR/private/ca.key.pem ]]; then
  [[ -r $DIR/public/ca.cert.pem && -r $DIR/private/ca.key.pem ]] ||
    die "'$DIR' has half a CA (public/ca.cert.pem and private/ca.key.pem must both be there); remove it or restore the missing file"
  note "keeping the CA in $DIR/public/ca.cert.pem"
else
  note "creating the CA '$CA_NAME' in $DIR"
  new_key "$TMP/ca.key.pem"
  sign_cert "$CA_NAME" "$TMP/ca.key.pem" "$TMP/ca.cert.pem" ext_ca \
    "$(openssl_time -1)" "$(openssl_time 3650)" selfsign
  mv -f "$TMP/ca.key.pem" "$DIR/private/ca.key.pem"
  mv -f "$TMP/ca.cert.pem" "$DIR/public/ca.cert.pem"
fi
for kind in identity_ca permissions_ca; do
  [[ -e $DIR/public/$kind.cert.pem ]] || link ca.cert.pem "$DIR/public/$kind.cert.pem"
  [[ -e $DIR/private/$kind.key.pem ]] || link ca.key.pem "$DIR/private/$kind.key.pem"
done

## Governance: one document for the domain.
cat >"$DIR/enclaves/governance.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range>
          <min>0</min>
          <max>232</max>
        </id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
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
EOF
smime_sign "$DIR/enclaves/governance.xml" "$DIR/enclaves/governance.p7s"

## Permissions by role. Topic names are DDS names: ROS topic /a/b is rt/a/b,
## service /n/s is rq/n/sRequest and rr/n/sReply; ros_discovery_info has no
## prefix. $1 = namespace ("" or /robot1), $2 = enclave (= node) path.
topics() {
  local t
  for t in "$@"; do echo "            <topic>$t</topic>"; done
}

# The ROS 2 plumbing every node needs: graph information, logging, parameter
# events, its own parameter services, the clock (global and namespaced, as
# the launcher remaps /clock for a namespaced robot).
plumbing_pub() { echo ros_discovery_info rt/rosout rt/parameter_events "rr$2/*"; }
plumbing_sub() { echo ros_discovery_info rt/parameter_events rt/clock "rt$1/clock" "rq$2/*"; }

role_pub() {
  local ns="$1"
  case "$3" in
    simulator) echo "rt$ns/ultrasonic/left rt$ns/ultrasonic/right rt$ns/colour/left rt$ns/colour/right rt$ns/odom rt$ns/reward rt$ns/episode rt/clock rt$ns/clock" ;;
    brain) echo "rt$ns/cmd_vel rt$ns/brain/dopamine rt$ns/brain/spike_counts rt$ns/brain/group_weights rt$ns/brain/spike_raster" ;;
    reward) echo "rt$ns/reward" ;;
    scan_to_range) echo "rt$ns/ultrasonic/left rt$ns/ultrasonic/right" ;;
    operator) echo "rt$ns/wheel_commands rt$ns/brain/phase" ;;
    viewer | none) ;;
  esac
}
role_sub() {
  local ns="$1"
  case "$3" in
    simulator) echo "rt$ns/cmd_vel rt$ns/wheel_commands" ;;
    brain) echo "rt$ns/ultrasonic/left rt$ns/ultrasonic/right rt$ns/colour/left rt$ns/colour/right rt$ns/reward rt$ns/brain/phase" ;;
    reward) echo "rt$ns/ultrasonic/left rt$ns/ultrasonic/right rt$ns/colour/left rt$ns/colour/right" ;;
    scan_to_range) echo "rt$ns/scan" ;;
    viewer | operator) echo "rt$ns/* rt/rosout" ;;
    none) ;;
  esac
}

write_permissions() { # ENCLAVE ROLE NOT_BEFORE NOT_AFTER OUT
  local enclave="$1" role="$2" nb="$3" na="$4" out="$5"
  local ns="${enclave%/*}"
  # shellcheck disable=SC2046
  cat >"$out" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$enclave">
      <subject_name>CN=$enclave</subject_name>
      <validity>
        <not_before>$nb</not_before>
        <not_after>$na</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range>
            <min>0</min>
            <max>232</max>
          </id_range>
        </domains>
        <publish>
          <topics>
$(topics $(plumbing_pub "$ns" "$enclave") $(role_pub "$ns" "$enclave" "$role"))
          </topics>
        </publish>
        <subscribe>
          <topics>
$(topics $(plumbing_sub "$ns" "$enclave") $(role_sub "$ns" "$enclave" "$role"))
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

## Enclaves.
for e in "${ENCLAVES[@]}"; do
  enclave="${e%%=*}"
  if [[ $e == *=* ]]; then
    role="${e#*=}"
  else
    role="${enclave##*/}"
    if [[ " ${ROLES[*]} " != *" $role "* ]]; then
      note "enclave $enclave: '$role' is no known role; it gets the ROS 2 plumbing only (give PATH=ROLE to choose one)"
      role=none
    fi
  fi
  edir="$DIR/enclaves${enclave}"
  mkdir -p "$edir" 2>/dev/null || die "cannot create '$edir'"
  [[ -w $edir ]] || die "'$edir' is not writable"

  if [[ $FORCE -eq 0 && -e $edir/cert.pem && -e $edir/key.pem ]]; then
    note "enclave $enclave ($role): keeping its key and certificate"
  else
    note "enclave $enclave ($role): new key and certificate"
    start="${NOT_BEFORE:-$(openssl_time -1)}"
    end="${NOT_AFTER:-$(openssl_time "$DAYS")}"
    new_key "$edir/key.pem.tmp"
    sign_cert "$enclave" "$edir/key.pem.tmp" "$edir/cert.pem.tmp" ext_enclave "$start" "$end" \
      "$DIR/public/identity_ca.cert.pem" "$DIR/private/identity_ca.key.pem"
    mv -f "$edir/key.pem.tmp" "$edir/key.pem"
    mv -f "$edir/cert.pem.tmp" "$edir/cert.pem"
  fi

  # The grant is valid as long as the certificate (as SROS2 writes it).
  nb="$(openssl x509 -in "$edir/cert.pem" -noout -startdate -dateopt iso_8601 2>/dev/null | sed 's/^notBefore=//')" || true
  na="$(openssl x509 -in "$edir/cert.pem" -noout -enddate -dateopt iso_8601 2>/dev/null | sed 's/^notAfter=//')" || true
  if [[ $nb =~ ^([0-9-]+)\ ([0-9:]+)Z$ ]]; then nb="${BASH_REMATCH[1]}T${BASH_REMATCH[2]}"; else
    nb="$(xml_time "${NOT_BEFORE:-$(openssl_time -1)}")"
  fi
  if [[ $na =~ ^([0-9-]+)\ ([0-9:]+)Z$ ]]; then na="${BASH_REMATCH[1]}T${BASH_REMATCH[2]}"; else
    na="$(xml_time "${NOT_AFTER:-$(openssl_time "$DAYS")}")"
  fi

  # From DIR/enclaves/a/b back to DIR: one .. per component, one for enclaves/.
  rel="$(echo "${enclave#/}" | sed 's#[^/]*#..#g')/.."
  link "$rel/public/identity_ca.cert.pem" "$edir/identity_ca.cert.pem"
  link "$rel/public/permissions_ca.cert.pem" "$edir/permissions_ca.cert.pem"
  link "$rel/enclaves/governance.p7s" "$edir/governance.p7s"

  write_permissions "$enclave" "$role" "$nb" "$na" "$edir/permissions.xml"
  smime_sign "$edir/permissions.xml" "$edir/permissions.p7s"
done

note "keystore ready: $DIR (export ROS_SECURITY_KEYSTORE=$DIR ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce)"
