"""ros2msg: ROS 2 message types built at run time from `.msg` files.

The message registry of scripts/ros2_inspect.py: parses `.msg` files (the
project's msgs/msg, our copies of the Jazzy ones under msgs/ros2, any other
given paths, and a sourced ROS 2 install's share/<pkg>/msg), turns each into
a Cyclone DDS IDL class, and converts samples to and from plain Python values
(YAML/JSON), checking types, bounds and names as rosidl does.
"""

import math
import os
import re
import struct
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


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
