#!/usr/bin/env python3
"""ros2_inspect: `ros2 topic list / echo / pub` for snn-nav, without ROS 2.

Talks DDS directly through Cyclone DDS (PyPI `cyclonedds`, installed into
.venv/ by scripts/setup-python.sh) and builds the message types at run time
from `.msg` files: the project's own (msgs/msg/*.msg, package snn_nav_msgs),
our copies of the standard Jazzy ones (msgs/ros2/<pkg>/msg/*.msg), any given
with --msg-path or $SNN_NAV_MSG_PATH, and, if a ROS 2 install is sourced,
those under $AMENT_PREFIX_PATH/share/<pkg>/msg/. Topic and type names are
ROS 2's: topic /ultrasonic/left is DDS topic rt/ultrasonic/left, type
sensor_msgs/msg/Range is DDS type sensor_msgs::msg::dds_::Range_.

Usage (from the repository root, after scripts/setup-python.sh):

  .venv/bin/python scripts/ros2_inspect.py list -t
      /ultrasonic/left [sensor_msgs/msg/Range]   (like `ros2 topic list -t`)
  .venv/bin/python scripts/ros2_inspect.py echo /ultrasonic/left
      YAML, one sample after another, `---` between them
  .venv/bin/python scripts/ros2_inspect.py echo /odom --once --json
      one JSON object per line (non-finite floats as "inf", "-inf", "nan")
  .venv/bin/python scripts/ros2_inspect.py echo /colour/left snn_nav_msgs/msg/ColourReading --count 5 --field colour
  .venv/bin/python scripts/ros2_inspect.py pub /cmd_vel geometry_msgs/msg/Twist '{linear: {x: 0.1}, angular: {z: 0.5}}' --rate 10
  .venv/bin/python scripts/ros2_inspect.py pub /cmd_vel geometry_msgs/msg/Twist '{linear: {x: 0.1}}' --once
  .venv/bin/python scripts/ros2_inspect.py show sensor_msgs/msg/Range     (like `ros2 interface show`)
  .venv/bin/python scripts/ros2_inspect.py types                          (the types it knows)

Common options: --domain N (default $ROS_DOMAIN_ID, else 0), --msg-path DIR,
--network (see below). Run `ros2_inspect.py COMMAND --help` for the rest.

QoS. echo's default (--qos auto) looks at the topic's publishers like
`ros2 topic echo`: a reliable reader if they are all reliable, else best
effort (a reliable reader never matches a best-effort writer), and
transient local if they all are (so latched topics such as /episode replay
their history). With no publisher yet it falls back to best effort,
volatile, which matches any writer. pub defaults to rclpy's: reliable,
volatile, keep last 10.

Values for pub are YAML (or JSON) like `ros2 topic pub`: missing fields take
their .msg defaults, unknown fields are errors; a builtin_interfaces/Time
field may be `now`, a std_msgs/Header field `auto` (stamp now, empty frame).

Network. By default all DDS traffic stays on loopback: CYCLONEDDS_URI is set
to scripts/cyclonedds-loopback.xml (interface lo, no multicast, peers
127.0.0.1), matching the snn-nav nodes' loopback default. For a real
multi-host robot pass --network: CYCLONEDDS_URI is then left as you set it
(unset, Cyclone DDS uses multicast on its default interface); name your
interface there, e.g.
  CYCLONEDDS_URI='<General><Interfaces><NetworkInterface name="eth0"/></Interfaces></General>' \\
    .venv/bin/python scripts/ros2_inspect.py list -t --network
and start the nodes with their matching option.

Exit status: 0 on success; 1 when echo got fewer samples than asked for in
--timeout, when pub found no subscriber in time, or on bad input (the
message names the culprit).
"""

import argparse
import json
import math
import os
import re
import struct
import sys
import time
from pathlib import Path

SCRIPTS = Path(__file__).resolve().parent
REPO = SCRIPTS.parent
LOOPBACK_CONFIG = SCRIPTS / "cyclonedds-loopback.xml"


class UserError(Exception):
    """Bad input or an unmet expectation: printed without a traceback."""


# ---------------------------------------------------------------------------
# .msg files

PRIMITIVES = {
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16",
    "uint16", "int32", "uint32", "int64", "uint64",
}
INT_RANGES = {
    "byte": (0, 2**8 - 1), "char": (0, 2**8 - 1), "uint8": (0, 2**8 - 1),
    "int8": (-2**7, 2**7 - 1), "int16": (-2**15, 2**15 - 1), "uint16": (0, 2**16 - 1),
    "int32": (-2**31, 2**31 - 1), "uint32": (0, 2**32 - 1),
    "int64": (-2**63, 2**63 - 1), "uint64": (0, 2**64 - 1),
}
FIELD_NAME = re.compile(r"^(?!.*__)(?!.*_$)[a-z][a-z0-9_]*$")
CONSTANT_NAME = re.compile(r"^(?!.*__)(?!.*_$)[A-Z][A-Z0-9_]*$")
TYPE_RE = re.compile(
    r"^(?P<base>[A-Za-z][A-Za-z0-9_/]*)(?:<=(?P<strbound>\d+))?"
    r"(?:\[(?P<array>(?:<=)?\d*)\])?$"
)


class FieldType:
    """A .msg type: base (primitive, 'string', 'wstring' or 'pkg/Name'),
    string bound, and array kind (None, 'fixed', 'sequence') with size/bound."""

    def __init__(self, text, package):
        m = TYPE_RE.match(text)
        if not m:
            raise ValueError("bad type '%s'" % text)
        base = m.group("base")
        self.str_bound = int(m.group("strbound")) if m.group("strbound") else None
        if base in PRIMITIVES or base in ("string", "wstring"):
            self.base = base
        else:
            pkg, _, name = base.rpartition("/")
            if not re.match(r"^[A-Z][A-Za-z0-9]*$", name):
                raise ValueError("unknown type '%s'" % base)
            self.base = "%s/%s" % (pkg or package, name)
        if self.str_bound is not None and self.base not in ("string", "wstring"):
            raise ValueError("only strings can be bounded with <=: '%s'" % text)
        array = m.group("array")
        if array is None:
            self.array, self.size = None, None
        elif array == "":
            self.array, self.size = "sequence", None
        elif array.startswith("<="):
            self.array, self.size = "sequence", int(array[2:])
        else:
            self.array, self.size = "fixed", int(array)

    @property
    def is_message(self):
        return "/" in self.base

    def __str__(self):
        s = self.base
        if self.str_bound is not None:
            s += "<=%d" % self.str_bound
        if self.array == "fixed":
            s += "[%d]" % self.size
        elif self.array == "sequence":
            s += "[<=%d]" % self.size if self.size else "[]"
        return s


class MsgSpec:
    def __init__(self, package, name, text, path=None):
        self.package, self.name, self.text, self.path = package, name, text, path
        self.fields = []      # (name, FieldType, default literal text or None)
        self.constants = []   # (name, FieldType, value text)
        for number, raw in enumerate(text.splitlines(), 1):
            code = raw.split("#", 1)[0].rstrip()
            if not code.strip():
                continue
            where = "%s/msg/%s.msg:%d" % (package, name, number)
            type_text, _, rest = code.partition(" ")
            rest = rest.strip()
            if not type_text or not rest:
                raise UserError("%s: cannot parse '%s'" % (where, code.strip()))
            try:
                ftype = FieldType(type_text, package)
            except ValueError as e:
                raise UserError("%s: %s" % (where, e))
            if "=" in rest:
                cname, _, value = rest.partition("=")
                if not CONSTANT_NAME.match(cname.strip()):
                    raise UserError("%s: bad constant name '%s'" % (where, cname.strip()))
                self.constants.append((cname.strip(), ftype, value.strip()))
            else:
                fname, _, default = rest.partition(" ")
                if not FIELD_NAME.match(fname):
                    raise UserError("%s: bad field name '%s'" % (where, fname))
                self.fields.append((fname, ftype, default.strip() or None))

    @property
    def full_name(self):
        return "%s/msg/%s" % (self.package, self.name)

    @property
    def dds_name(self):
        return "%s::msg::dds_::%s_" % (self.package, self.name)


def default_msg_paths():
    paths = [REPO / "msgs", REPO / "msgs" / "ros2"]
    for entry in os.environ.get("SNN_NAV_MSG_PATH", "").split(os.pathsep):
        if entry:
            paths.append(Path(entry))
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            paths.append(Path(prefix) / "share")
    return paths


def package_name_of(directory):
    xml = directory / "package.xml"
    if xml.is_file():
        m = re.search(r"<name>\s*([^<\s]+)\s*</name>", xml.read_text())
        if m:
            return m.group(1)
    return directory.name


class Registry:
    """Every .msg found on the search path, first definition wins."""

    def __init__(self, paths):
        self.specs = {}
        self._classes = {}
        for path in paths:
            path = Path(path)
            if (path / "msg").is_dir():
                self._load_package(package_name_of(path), path / "msg")
            elif path.is_dir():
                for sub in sorted(path.iterdir()):
                    if (sub / "msg").is_dir():
                        self._load_package(package_name_of(sub), sub / "msg")

    def _load_package(self, package, msg_dir):
        for f in sorted(msg_dir.glob("*.msg")):
            key = "%s/%s" % (package, f.stem)
            if key not in self.specs:
                self.specs[key] = MsgSpec(package, f.stem, f.read_text(), f)

    def lookup(self, type_name):
        """Accepts pkg/msg/Name, pkg/Name or pkg::msg::dds_::Name_."""
        name = type_name.strip()
        m = re.match(r"^(\w+)::msg::dds_::(\w+)_$", name)
        if m:
            key = "%s/%s" % m.groups()
        else:
            parts = name.split("/")
            if len(parts) == 3 and parts[1] == "msg":
                key = "%s/%s" % (parts[0], parts[2])
            elif len(parts) == 2:
                key = name
            else:
                raise UserError("bad type name '%s' (want e.g. sensor_msgs/msg/Range)" % type_name)
        if key not in self.specs:
            raise UserError(
                "unknown message type '%s': no %s.msg on the search path (add its package with --msg-path)"
                % (type_name, key.replace("/", "/msg/"))
            )
        return self.specs[key]

    # -- Cyclone DDS types ---------------------------------------------------

    def idl_class(self, spec, _stack=()):
        from cyclonedds.idl import make_idl_struct
        from cyclonedds.idl import types as t

        key = spec.full_name
        if key in self._classes:
            return self._classes[key]
        if key in _stack:
            raise UserError("%s is defined recursively" % key)
        scalar = {
            "bool": bool, "byte": t.uint8, "char": t.uint8, "float32": t.float32,
            "float64": t.float64, "int8": t.int8, "uint8": t.uint8, "int16": t.int16,
            "uint16": t.uint16, "int32": t.int32, "uint32": t.uint32, "int64": t.int64,
            "uint64": t.uint64,
        }
        fields = {}
        for fname, ftype, _ in spec.fields:
            if ftype.base in scalar:
                element = scalar[ftype.base]
            elif ftype.base == "string":
                element = t.bounded_str[ftype.str_bound] if ftype.str_bound else str
            elif ftype.base == "wstring":
                raise UserError("%s.%s: wstring is not supported" % (key, fname))
            else:
                element = self.idl_class(self.lookup(ftype.base), _stack + (key,))
            if ftype.array == "fixed":
                element = t.array[element, ftype.size]
            elif ftype.array == "sequence":
                element = t.sequence[element, ftype.size] if ftype.size else t.sequence[element]
            fields[fname] = element
        cls = make_idl_struct(spec.name + "_", spec.dds_name, fields)
        self._classes[key] = cls
        return cls

    # -- values --------------------------------------------------------------

    def to_plain(self, spec, sample):
        """A Cyclone sample as nested dicts / lists / Python scalars, in field
        order; float32 values as their shortest decimal."""
        out = {}
        for fname, ftype, _ in spec.fields:
            out[fname] = self._plain_field(ftype, getattr(sample, fname))
        return out

    def _plain_field(self, ftype, value):
        def element(v):
            if ftype.is_message:
                return self.to_plain(self.lookup(ftype.base), v)
            if ftype.base == "float32":
                return shortest_f32(v)
            if ftype.base == "float64":
                return float(v)
            return v

        if ftype.array:
            return [element(v) for v in value]
        return element(value)

    def from_plain(self, spec, data, path=""):
        """Builds a Cyclone sample from YAML/JSON-like data: missing fields
        take the .msg defaults, unknown ones are errors."""
        where = path or spec.full_name
        if data is None:
            data = {}
        if spec.full_name == "std_msgs/msg/Header" and data == "auto":
            data = {"stamp": "now"}
        if spec.full_name == "builtin_interfaces/msg/Time" and data == "now":
            ns = time.time_ns()
            data = {"sec": ns // 10**9, "nanosec": ns % 10**9}
        if not isinstance(data, dict):
            raise UserError("%s: want a mapping of fields for %s, got %r" % (where, spec.full_name, data))
        names = [f[0] for f in spec.fields]
        unknown = [k for k in data if k not in names]
        if unknown:
            raise UserError(
                "%s: %s has no field %s (fields: %s)"
                % (where, spec.full_name, ", ".join(map(repr, unknown)), ", ".join(names))
            )
        values = {}
        for fname, ftype, default in spec.fields:
            fpath = "%s.%s" % (path, fname) if path else fname
            if fname in data:
                values[fname] = self._field_from_plain(ftype, data[fname], fpath)
            elif default is not None:
                values[fname] = self._field_from_plain(ftype, parse_default(default, ftype), fpath)
            else:
                values[fname] = self._zero(ftype)
        return self.idl_class(spec)(**values)

    def _zero(self, ftype):
        def element():
            if ftype.is_message:
                return self.from_plain(self.lookup(ftype.base), None)
            if ftype.base == "bool":
                return False
            if ftype.base in ("float32", "float64"):
                return 0.0
            if ftype.base == "string":
                return ""
            return 0

        if ftype.array == "fixed":
            return [element() for _ in range(ftype.size)]
        if ftype.array == "sequence":
            return []
        return element()

    def _field_from_plain(self, ftype, value, path):
        if ftype.array:
            if not isinstance(value, (list, tuple)):
                raise UserError("%s: want a list for %s, got %r" % (path, ftype, value))
            if ftype.array == "fixed" and len(value) != ftype.size:
                raise UserError("%s: %s wants exactly %d elements, got %d" % (path, ftype, ftype.size, len(value)))
            if ftype.array == "sequence" and ftype.size and len(value) > ftype.size:
                raise UserError("%s: %s allows at most %d elements, got %d" % (path, ftype, ftype.size, len(value)))
            return [self._scalar_from_plain(ftype, v, "%s[%d]" % (path, i)) for i, v in enumerate(value)]
        return self._scalar_from_plain(ftype, value, path)

    def _scalar_from_plain(self, ftype, value, path):
        base = ftype.base
        if ftype.is_message:
            return self.from_plain(self.lookup(base), value, path)
        if base == "bool":
            if isinstance(value, bool) or value in (0, 1):
                return bool(value)
            raise UserError("%s: want true or false, got %r" % (path, value))
        if base in INT_RANGES:
            if isinstance(value, bool) or not isinstance(value, int):
                raise UserError("%s: want an integer (%s), got %r" % (path, base, value))
            lo, hi = INT_RANGES[base]
            if not lo <= value <= hi:
                raise UserError("%s: %d is out of range for %s [%d, %d]" % (path, value, base, lo, hi))
            return value
        if base in ("float32", "float64"):
            if isinstance(value, str):
                word = value.strip().lower().replace(".", "")
                if word.lstrip("+-") in ("inf", "infinity", "nan"):
                    return float(word)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise UserError("%s: want a number (%s), got %r" % (path, base, value))
            value = float(value)
            if base == "float32" and math.isfinite(value) and abs(value) > 3.4028234663852886e38:
                raise UserError("%s: %r does not fit a float32" % (path, value))
            return value
        if base == "string":
            if not isinstance(value, str):
                raise UserError("%s: want a string, got %r (quote it)" % (path, value))
            if ftype.str_bound is not None and len(value) > ftype.str_bound:
                raise UserError("%s: string longer than its bound %d" % (path, ftype.str_bound))
            return value
        raise UserError("%s: unsupported type %s" % (path, base))


def parse_default(text, ftype):
    """A .msg default literal as a Python value."""
    import yaml

    if ftype.array:
        return yaml.safe_load(text)
    if ftype.base == "string":
        if len(text) >= 2 and text[0] == text[-1] and text[0] in "'\"":
            return text[1:-1]
        return text
    if ftype.base == "bool":
        return text.lower() in ("true", "1")
    if ftype.base in ("float32", "float64"):
        return float(text)
    return int(text)


def shortest_f32(x):
    """The shortest decimal that reads back as the same float32 as x."""
    x = float(x)
    if not math.isfinite(x):
        return x
    target = struct.pack("<f", x)
    for digits in range(1, 10):
        candidate = float("%.*g" % (digits, x))
        if struct.pack("<f", candidate) == target:
            return candidate
    return x


def jsonable(value):
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, dict):
        return {k: jsonable(v) for k, v in value.items()}
    if isinstance(value, list):
        return [jsonable(v) for v in value]
    return value


def select_field(value, field_path):
    for part in field_path.split("."):
        if isinstance(value, dict) and part in value:
            value = value[part]
        elif isinstance(value, list) and part.isdigit() and int(part) < len(value):
            value = value[int(part)]
        else:
            raise UserError("no field '%s' in the message (at '%s')" % (field_path, part))
    return value


def format_yaml(value, flow_style=False):
    import yaml

    if not isinstance(value, (dict, list)):
        return yaml.safe_dump(value, default_flow_style=flow_style).replace("\n...\n", "\n").rstrip("\n")
    return yaml.safe_dump(value, sort_keys=False, default_flow_style=flow_style, width=1 << 30).rstrip("\n")


# ---------------------------------------------------------------------------
# Names

def ros_to_dds_topic(name):
    if name.startswith("rt/"):
        return name
    if not name.startswith("/"):
        name = "/" + name
    if not re.match(r"^(/[A-Za-z_][A-Za-z0-9_]*)+$", name):
        raise UserError("bad topic name '%s' (want e.g. /ultrasonic/left)" % name)
    return "rt" + name


def dds_to_ros_topic(name):
    return name[2:] if name.startswith("rt/") else None


def dds_to_ros_type(type_name):
    m = re.match(r"^(\w+)::(msg|srv|action)::dds_::(\w+?)_$", type_name)
    return "%s/%s/%s" % m.groups() if m else type_name


# ---------------------------------------------------------------------------
# DDS

def domain_id(args):
    if args.domain is not None:
        return args.domain
    text = os.environ.get("ROS_DOMAIN_ID", "").strip()
    if not text:
        return 0
    if not text.isdigit() or not 0 <= int(text) <= 232:
        raise UserError("ROS_DOMAIN_ID must be an integer in [0, 232], got '%s'" % text)
    return int(text)


def configure_network(args):
    """Loopback unless --network: must run before Cyclone DDS creates a domain."""
    if args.network:
        return
    if not LOOPBACK_CONFIG.is_file():
        raise UserError("missing %s" % LOOPBACK_CONFIG)
    previous = os.environ.get("CYCLONEDDS_URI")
    uri = LOOPBACK_CONFIG.as_uri()
    if previous and previous != uri:
        print("ros2_inspect: ignoring CYCLONEDDS_URI (loopback only); pass --network to use it", file=sys.stderr)
    os.environ["CYCLONEDDS_URI"] = uri


def participant(args):
    configure_network(args)
    from cyclonedds.domain import DomainParticipant

    return DomainParticipant(domain_id(args))


def seconds(s):
    return int(s * 1e9)


def make_qos(reliability, durability, depth, for_writer):
    from cyclonedds.qos import Policy, Qos

    policies = [Policy.History.KeepLast(depth)]
    if reliability == "reliable":
        policies.append(Policy.Reliability.Reliable(max_blocking_time=seconds(1.0)))
    else:
        policies.append(Policy.Reliability.BestEffort)
    policies.append(Policy.Durability.TransientLocal if durability == "transient_local" else Policy.Durability.Volatile)
    # XCDR1 on the wire: what rustdds reads and writes (XCDR2 writers do not
    # match it). Readers accept both.
    policies.append(Policy.DataRepresentation(use_cdrv0_representation=True, use_xcdrv2_representation=not for_writer))
    return Qos(*policies)


def policy_names(qos):
    return [repr(p) for p in qos] if qos is not None else []


class Discovery:
    """Collects the DDS endpoints of the domain from the builtin topics."""

    def __init__(self, dp):
        from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication, BuiltinTopicDcpsSubscription

        self.pub_reader = BuiltinDataReader(dp, BuiltinTopicDcpsPublication)
        self.sub_reader = BuiltinDataReader(dp, BuiltinTopicDcpsSubscription)
        self.publications = {}
        self.subscriptions = {}

    def poll(self):
        for reader, endpoints in ((self.pub_reader, self.publications), (self.sub_reader, self.subscriptions)):
            for s in reader.take(N=1000):
                if s.topic_name is None:
                    # An endpoint that went away: only its key is valid.
                    endpoints.pop(s.key, None)
                else:
                    endpoints[s.key] = s

    def writers_on(self, dds_topic):
        return [s for s in self.publications.values() if s.topic_name == dds_topic]


def wait_for_writers(discovery, dds_topic, timeout):
    deadline = time.monotonic() + timeout
    while True:
        discovery.poll()
        writers = discovery.writers_on(dds_topic)
        if writers or time.monotonic() >= deadline:
            return writers
        time.sleep(0.02)


def is_reliable(qos):
    return any(p.startswith("Policy.Reliability.Reliable") for p in policy_names(qos))


def is_latched(qos):
    return any(p.startswith("Policy.Durability.TransientLocal") for p in policy_names(qos))


def reader_qos_for(writers, reliability, durability):
    """ros2 topic echo's rule: reliable / transient local only if every
    publisher is; with none known, best effort and volatile (match anyone)."""
    if reliability == "auto":
        reliability = "reliable" if writers and all(is_reliable(w.qos) for w in writers) else "best_effort"
    if durability == "auto":
        durability = "transient_local" if writers and all(is_latched(w.qos) for w in writers) else "volatile"
    return reliability, durability


# ---------------------------------------------------------------------------
# Commands

def cmd_list(args, registry):
    dp = participant(args)
    discovery = Discovery(dp)
    wanted = {ros_to_dds_topic(t) for t in args.wait_for}
    deadline = time.monotonic() + args.timeout
    while True:
        discovery.poll()
        seen = {s.topic_name for s in discovery.publications.values()} | {
            s.topic_name for s in discovery.subscriptions.values()
        }
        if wanted and wanted <= seen:
            break
        if time.monotonic() >= deadline:
            break
        time.sleep(0.02)
    missing = wanted - seen
    topics = {}
    for kind, samples in (("publishers", discovery.publications), ("subscribers", discovery.subscriptions)):
        for s in samples.values():
            name = s.topic_name if args.all else dds_to_ros_topic(s.topic_name)
            if name is None:
                continue
            entry = topics.setdefault(name, {"name": name, "types": [], "publishers": 0, "subscribers": 0})
            ros_type = s.type_name if args.all else dds_to_ros_type(s.type_name)
            if ros_type not in entry["types"]:
                entry["types"].append(ros_type)
            entry[kind] += 1
    for name in sorted(topics):
        entry = topics[name]
        if args.json:
            print(json.dumps(entry))
        elif args.verbose:
            print("%s [%s] %d publisher(s), %d subscriber(s)" % (
                name, ", ".join(entry["types"]), entry["publishers"], entry["subscribers"]))
        elif args.show_types:
            print("%s [%s]" % (name, ", ".join(entry["types"])))
        else:
            print(name)
    sys.stdout.flush()
    if missing:
        raise UserError("not discovered within %.1f s: %s" % (
            args.timeout, ", ".join(sorted(dds_to_ros_topic(t) or t for t in missing))))
    return 0


def cmd_echo(args, registry):
    dds_topic = ros_to_dds_topic(args.topic)
    dp = participant(args)
    start = time.monotonic()
    spec = registry.lookup(args.type) if args.type else None
    adaptive = args.qos == "auto" or args.durability == "auto"
    discovery = Discovery(dp)
    writers = []
    if spec is None or adaptive:
        # Like ros2 topic echo, look at the publishers first (bounded wait).
        if spec is None:
            wait = args.timeout if args.timeout is not None else float("inf")
        else:
            wait = min(args.timeout if args.timeout is not None else 2.0, 2.0)
        writers = wait_for_writers(discovery, dds_topic, wait)
    if spec is None:
        if not writers:
            raise UserError("no publisher on %s within %.1f s, so its type is unknown: give TYPE" % (args.topic, wait))
        types = sorted({w.type_name for w in writers})
        if len(types) > 1:
            raise UserError("%s has publishers of several types (%s): give TYPE" % (args.topic, ", ".join(types)))
        spec = registry.lookup(types[0])
    elif writers and any(w.type_name != spec.dds_name for w in writers):
        other = sorted({dds_to_ros_type(w.type_name) for w in writers if w.type_name != spec.dds_name})
        print("ros2_inspect: warning: %s also has publishers of type %s, which will not match %s"
              % (args.topic, ", ".join(other), spec.full_name), file=sys.stderr)

    from cyclonedds.core import InstanceState, ReadCondition, SampleState, ViewState, WaitSet
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic

    topic = Topic(dp, dds_topic, registry.idl_class(spec))
    waitset = WaitSet(dp)
    current = {}

    def open_reader(qos_choice):
        if current:
            waitset.detach(current["condition"])  # the old reader goes with its last reference
        reader = DataReader(dp, topic, qos=make_qos(qos_choice[0], qos_choice[1], args.depth, False))
        condition = ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any)
        waitset.attach(condition)
        current.update(reader=reader, condition=condition, qos=qos_choice)
        if args.verbose:
            print("ros2_inspect: %s [%s], %d publisher(s), reader %s %s depth %d"
                  % (args.topic, spec.full_name, len(writers), qos_choice[0], qos_choice[1], args.depth),
                  file=sys.stderr)

    open_reader(reader_qos_for(writers, args.qos, args.durability))
    # With no publisher known yet the reader matches anyone; once publishers
    # show up, switch to what they call for (e.g. transient local history).
    watch = adaptive and not writers

    wanted = 1 if args.once else args.count
    received = 0
    deadline = None if args.timeout is None else start + args.timeout
    while wanted is None or received < wanted:
        remaining = None if deadline is None else deadline - time.monotonic()
        if remaining is not None and remaining <= 0:
            break
        waitset.wait(seconds(min(remaining, 0.1) if remaining is not None else 0.1))
        samples = current["reader"].take(N=64)
        if watch:
            discovery.poll()
            writers = [w for w in discovery.writers_on(dds_topic) if w.type_name == spec.dds_name]
            if writers:
                watch = False
                wanted_qos = reader_qos_for(writers, args.qos, args.durability)
                if wanted_qos != current["qos"]:
                    open_reader(wanted_qos)
        for sample in samples:
            value = registry.to_plain(spec, sample)
            if args.field:
                value = select_field(value, args.field)
            if args.json:
                print(json.dumps(jsonable(value), allow_nan=False))
            else:
                print(format_yaml(value, args.flow_style))
                print("---")
            sys.stdout.flush()
            received += 1
            if wanted is not None and received >= wanted:
                break
    if received < (wanted or 1):
        reliability, durability = current["qos"]
        hint = ""
        if reliability == "reliable" and any(not is_reliable(w.qos) for w in writers):
            hint = "; a reliable reader never matches a best-effort writer: use --qos best_effort or auto"
        raise UserError("got %d of %d sample(s) on %s [%s] within %.1f s (%d publisher(s) seen; reader %s %s%s)"
                        % (received, wanted or 1, args.topic, spec.full_name, args.timeout, len(writers),
                           reliability, durability, hint))
    return 0


def parse_values(text):
    import yaml

    try:
        return yaml.safe_load(text) if text.strip() else {}
    except yaml.YAMLError as e:
        raise UserError("cannot parse the values as YAML/JSON: %s" % e)


def cmd_pub(args, registry):
    spec = registry.lookup(args.type)
    values = parse_values(args.values)
    registry.from_plain(spec, values)  # validate before touching the network
    dds_topic = ros_to_dds_topic(args.topic)
    dp = participant(args)

    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic

    cls = registry.idl_class(spec)
    writer = DataWriter(dp, Topic(dp, dds_topic, cls), qos=make_qos(args.qos, args.durability, args.depth, True))
    times = 1 if args.once else args.times
    wait_subs = args.wait_matching_subscriptions
    if wait_subs is None:
        wait_subs = 1 if times is not None else 0
    started = time.monotonic()
    if wait_subs > 0:
        deadline = started + args.timeout
        while len(writer.get_matched_subscriptions()) < wait_subs:
            if time.monotonic() >= deadline:
                raise UserError("%d matching subscription(s) on %s [%s] not found within %.1f s (--wait-matching-subscriptions)"
                                % (wait_subs, args.topic, spec.full_name, args.timeout))
            time.sleep(0.01)
        if args.verbose:
            print("ros2_inspect: %d subscription(s) matched after %.3f s" % (
                len(writer.get_matched_subscriptions()), time.monotonic() - started), file=sys.stderr)
    period = 1.0 / args.rate if args.rate > 0 else 0.0
    count = 0
    next_time = time.monotonic()
    while times is None or count < times:
        sample = registry.from_plain(spec, values)  # fresh: `now` stamps advance
        writer.write(sample)
        count += 1
        if not args.quiet:
            print("publishing #%d: %s" % (count, json.dumps(jsonable(registry.to_plain(spec, sample)))))
            sys.stdout.flush()
        if times is not None and count >= times:
            break
        next_time += period
        delay = next_time - time.monotonic()
        if delay > 0:
            time.sleep(delay)
    if args.qos == "reliable":
        # Do not exit (and drop the history) before the readers have it.
        acked = writer.wait_for_acks(seconds(args.timeout))
        if args.verbose:
            print("ros2_inspect: %d sample(s) %s by %d subscription(s) after %.3f s" % (
                count, "acknowledged" if acked else "NOT acknowledged", len(writer.get_matched_subscriptions()),
                time.monotonic() - started), file=sys.stderr)
        if not acked:
            raise UserError("the subscriptions did not acknowledge within %.1f s" % args.timeout)
    # Stay a little before the writer disappears: rustdds readers (0.15)
    # stop offering a reliable writer's samples that they have not handed to
    # the application yet once that writer is gone, so a subscriber that
    # polls every few ms would lose a `--once` message (ros2 topic pub has
    # --keep-alive for the same reason).
    time.sleep(max(args.keep_alive, 0.0))
    return 0


def cmd_show(args, registry):
    spec = registry.lookup(args.type)
    print(spec.text.rstrip("\n"))
    return 0


def cmd_types(args, registry):
    for key in sorted(registry.specs):
        spec = registry.specs[key]
        print("%s  (%s)" % (spec.full_name, spec.path))
    return 0


def build_parser():
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--domain", type=int, default=None, help="DDS domain (default: $ROS_DOMAIN_ID, else 0)")
    common.add_argument("--network", action="store_true",
                        help="do not force loopback: use $CYCLONEDDS_URI as set (or Cyclone's defaults)")
    common.add_argument("--msg-path", action="append", default=[], metavar="DIR",
                        help="extra .msg search path: a package (DIR/msg/*.msg) or a tree (DIR/<pkg>/msg/*.msg)")

    parser = argparse.ArgumentParser(
        prog="ros2_inspect.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("list", parents=[common], help="list topics (ros2 topic list)")
    p.add_argument("-t", "--show-types", action="store_true", help="show each topic's types")
    p.add_argument("-v", "--verbose", action="store_true", help="show types and publisher/subscriber counts")
    p.add_argument("--json", action="store_true", help="one JSON object per topic")
    p.add_argument("--all", action="store_true", help="raw DDS topic and type names, services and non-ROS topics too")
    p.add_argument("--timeout", type=float, default=1.0, help="seconds to listen for discovery (default 1.0)")
    p.add_argument("--wait-for", action="append", default=[], metavar="TOPIC",
                   help="stop as soon as TOPIC is discovered (repeatable); fail if not within --timeout")
    p.set_defaults(func=cmd_list)

    p = sub.add_parser("echo", parents=[common], help="print a topic's messages (ros2 topic echo)")
    p.add_argument("topic")
    p.add_argument("type", nargs="?", help="e.g. sensor_msgs/msg/Range (default: the publishers' type)")
    p.add_argument("--once", action="store_true", help="print one message and exit")
    p.add_argument("--count", type=int, default=None, help="print N messages and exit")
    p.add_argument("--timeout", type=float, default=None,
                   help="give up after S seconds (exit 1 if fewer messages than asked for)")
    p.add_argument("--json", action="store_true", help="one JSON object per line instead of YAML")
    p.add_argument("--field", help="print only this field, e.g. header.stamp")
    p.add_argument("--flow-style", action="store_true", help="YAML flow style")
    p.add_argument("--qos", choices=["auto", "best_effort", "reliable"], default="auto",
                   help="reader reliability (default auto: as the publishers)")
    p.add_argument("--durability", choices=["auto", "volatile", "transient_local"], default="auto",
                   help="reader durability (default auto: as the publishers)")
    p.add_argument("--depth", type=int, default=100, help="reader history depth (default 100)")
    p.add_argument("-v", "--verbose", action="store_true", help="report the chosen QoS on stderr")
    p.set_defaults(func=cmd_echo)

    p = sub.add_parser("pub", parents=[common], help="publish a message (ros2 topic pub)")
    p.add_argument("topic")
    p.add_argument("type")
    p.add_argument("values", nargs="?", default="{}", help="YAML or JSON, e.g. '{linear: {x: 0.1}}'")
    p.add_argument("-r", "--rate", type=float, default=1.0, help="publishing rate in Hz (default 1)")
    p.add_argument("-t", "--times", type=int, default=None, help="publish N times and exit")
    p.add_argument("-1", "--once", action="store_true", help="publish once and exit")
    p.add_argument("-w", "--wait-matching-subscriptions", type=int, default=None,
                   help="wait for N matching subscriptions first (default 1 with --once/--times, else 0)")
    p.add_argument("--timeout", type=float, default=10.0,
                   help="seconds to wait for subscriptions and acknowledgements (default 10)")
    p.add_argument("--qos", choices=["reliable", "best_effort"], default="reliable",
                   help="writer reliability (default reliable, as rclpy)")
    p.add_argument("--durability", choices=["volatile", "transient_local"], default="volatile")
    p.add_argument("--depth", type=int, default=10, help="writer history depth (default 10)")
    p.add_argument("--keep-alive", type=float, default=0.5, metavar="S",
                   help="stay S seconds after the last message before exiting (default 0.5)")
    p.add_argument("-q", "--quiet", action="store_true", help="do not print what is published")
    p.add_argument("-v", "--verbose", action="store_true", help="report matching and acknowledgements on stderr")
    p.set_defaults(func=cmd_pub)

    p = sub.add_parser("show", parents=[common], help="print a message definition (ros2 interface show)")
    p.add_argument("type")
    p.set_defaults(func=cmd_show)

    p = sub.add_parser("types", parents=[common], help="list the message types found")
    p.set_defaults(func=cmd_types)
    return parser


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        if args.command == "echo" and args.count is not None and args.count < 1:
            raise UserError("--count must be >= 1")
        registry = Registry(default_msg_paths()[:2] + [Path(p) for p in args.msg_path] + default_msg_paths()[2:])
        return args.func(args, registry)
    except UserError as e:
        print("ros2_inspect: error: %s" % e, file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # e.g. `... | head`: stop quietly, as ros2 does.
        sys.stderr.close()
        return 0
    except ImportError as e:
        print("ros2_inspect: error: %s: run scripts/setup-python.sh and use .venv/bin/python" % e, file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
