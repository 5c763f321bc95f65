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
import sys
import time
from pathlib import Path

# The message registry (.msg parsing, sample conversion); scripts/ is on
# sys.path as this script's own directory.
from ros2msg import Registry, UserError, default_msg_paths

SCRIPTS = Path(__file__).resolve().parent
LOOPBACK_CONFIG = SCRIPTS / "cyclonedds-loopback.xml"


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
