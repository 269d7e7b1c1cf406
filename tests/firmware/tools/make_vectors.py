#!/usr/bin/env python3
"""Writes tests/core/protocol/data/vectors.json: framed packets with their meaning.

An encoder of its own, written from docs/protocol.md and the layout file, so the
firmware's C encoder and the console's decoder are both checked against something
they do not share. Run from anywhere: python3 tests/firmware/tools/make_vectors.py
"""
import json
import math
import struct
from decimal import Decimal
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
LAYOUT = json.loads((ROOT / "resources/protocol/cairn-robot.json").read_text())
OUT = ROOT / "tests/core/protocol/data/vectors.json"

ROBOT, CONSOLE = 5, 254
GENERAL = [
    {"name": "enable", "type": "u8", "min": 0, "max": 1},
    {"name": "scan_interval", "type": "u8", "min": 1, "max": 255},
    {"name": "auto_report", "type": "u8", "min": 0, "max": 1},
    {"name": "report_interval", "type": "u8", "min": 1, "max": 255},
]
FMT = {"u8": "<B", "i8": "<b", "u16": "<H", "i16": "<h", "u32": "<I", "i32": "<i", "f32": "<f"}
LIMITS = {"u8": (0, 255), "i8": (-128, 127), "u16": (0, 65535), "i16": (-32768, 32767),
          "u32": (0, 2**32 - 1), "i32": (-2**31, 2**31 - 1)}
DYADIC = [0.5, 1.25, 30.0, 0.375, 1.125, 0.875, 2.5, 12.75, 100.5, 1.0]


def camel(snake):
    return "".join(p.capitalize() for p in snake.split("_"))


def engineering(raw, scale):
    """raw * scale as an exact decimal, printed without binary noise."""
    value = Decimal(raw) * Decimal(repr(scale))
    return int(value) if value == value.to_integral_value() and scale >= 1 else float(value)


def auto_raw(field, i):
    """A raw value inside the field's range (and the type's), varied by position."""
    t, scale = field["type"], field.get("scale", 1)
    lo, hi = LIMITS[t]
    if "min" in field:
        lo = max(lo, math.ceil(field["min"] / scale - 1e-9))
    if "max" in field:
        hi = min(hi, math.floor(field["max"] / scale + 1e-9))
    if "enum" in field:
        keys = sorted(int(k) for k in field["enum"])
        return keys[i % len(keys)]
    if "min" not in field and "max" not in field:
        base = {"u8": 17, "i8": -5, "u16": 4660, "i16": -1234, "u32": 123456789, "i32": -12345678}[t]
        return base + (i if base >= 0 else -i)
    return lo + round((hi - lo) * (0.3 + 0.1 * (i % 5)))


def auto_value(field, i):
    if field["type"] == "f32":
        for k in range(len(DYADIC)):
            v = DYADIC[(i + k) % len(DYADIC)]
            if field.get("min", -1e30) <= v <= field.get("max", 1e30):
                return v
        return field.get("min", 0.0)
    return engineering(auto_raw(field, i), field.get("scale", 1))


def encode_value(field, value):
    if field["type"] == "f32":
        return struct.pack("<f", value)
    raw = round(Decimal(repr(value)) / Decimal(repr(field.get("scale", 1))))
    return struct.pack(FMT[field["type"]], int(raw))


def encode(fields, values):
    out = b""
    for f in fields:
        if "fields" in f:  # a group: one JSON array per member, interleaved on the wire
            n = len(values[f["name"] + "." + f["fields"][0]["name"]])
            for k in range(n):
                for c in f["fields"]:
                    out += encode_value(c, values[f["name"] + "." + c["name"]][k])
        elif "count" in f:
            out += b"".join(encode_value(f, v) for v in values[f["name"]])
        else:
            out += encode_value(f, values[f["name"]])
    return out


def fill(fields, overrides):
    values = {}
    for i, f in enumerate(fields):
        if f["name"] in overrides:
            values[f["name"]] = overrides[f["name"]]
        elif "fields" in f and all(f["name"] + "." + c["name"] in overrides for c in f["fields"]):
            pass  # taken member by member below
        elif "fields" in f or "count" in f:
            raise SystemExit("give array field %s explicitly" % f["name"])
        else:
            values[f["name"]] = auto_value(f, i)
    for f in fields:  # group members come as "group.member"
        if "fields" in f:
            for c in f["fields"]:
                values[f["name"] + "." + c["name"]] = overrides[f["name"] + "." + c["name"]]
            values.pop(f["name"], None)
    return values


def frame(kind, dst, src, ptype, payload):
    header = b"\x2a\x2a" if kind == "report" else b"\x23\x23"
    body = bytes([dst, len(payload) + 2, src, ptype]) + payload
    assert len(payload) <= 253
    return header + body + bytes([sum(body) & 0xFF])


cases = []


def case(name, kind, ptype, packet, fields, values, dst=None, src=None):
    if dst is None:
        dst = CONSOLE if kind == "report" else ROBOT
    if src is None:
        src = ROBOT if kind == "report" else CONSOLE
    cases.append({"name": name, "hex": frame(kind, dst, src, ptype, encode(fields, values)).hex(),
                  "kind": kind, "dst": dst, "src": src, "type": ptype, "packet": packet, "fields": values})


# Settings chosen to look like a robot, where the automatic choice would not.
SETTINGS = {
    "communication": {"enable": 1, "scan_interval": 1, "auto_report": 0, "report_interval": 50, "robot_id": 5,
                      "report_destination": 254, "ack_destination": 254, "auto_ack": 1, "tick_ms": 20},
    "dead_reckoning": {"enable": 1, "scan_interval": 1, "auto_report": 1, "report_interval": 5,
                       "wheel_diameter": 0.125, "gear_ratio": 30.0, "pulses_per_rev": 500, "wheel_base": 0.375,
                       "umb_cl": 1.0, "umb_cr": 0.984375, "umb_eb": 1.015625},
    "laser": {"fov": 180, "resolution": 0.5, "max_range": 20},
    "obstacle_avoidance": {"stop_distance": 0.25, "slow_distance": 0.6},
    "waypoint_navigation": {"k_rho": 0.75, "k_alpha": 2.0, "k_heading": 1.5},
}
DATA = {
    "ultrasonic": {"count": 3, "echo": [5831, 0, 17492]},
    "infrared": {"count": 2, "range": [0.412, 1.5]},
    "laser": {"time": 61.22, "scan_id": 42, "fragment": 1, "fragment_count": 4, "first_index": 91, "angle_min": -90,
              "angle_step": 0.5, "range": [round(1.0 + 0.011 * k, 3) for k in range(120)]},
    "depth_camera": {"time": 4294967.295, "cloud_id": 7, "fragment": 2, "fragment_count": 30, "first_index": 80,
                     "point.x": [round(1.5 + 0.01 * k, 3) for k in range(40)],
                     "point.y": [round(0.6 - 0.03 * k, 3) for k in range(40)],
                     "point.z": [round(-0.3 + 0.02 * k, 3) for k in range(40)]},
    "dead_reckoning": {"time": 12.34, "x": 1.2345, "y": -0.5, "theta": -3.1415, "v": 0.25, "w": -0.125,
                       "left_ticks": 1234567, "right_ticks": -7654321},
    "compass": {"heading": 359.99, "accepted": 1},
    "vision_heading": {"time": 12.26, "heading": 271.5, "latency": 0.2},
    "gps": {"lat": 45.815, "lon": 15.9819, "alt": 120.5, "fix": 2, "satellites": 9},
    "range_bearing": {"count": 3, "barcode": [7, 12, 301], "subject": [7, 12, 0], "range": [2.345, 0.812, 7.95],
                      "bearing": [1.571, -0.25, -3.141]},
}

for p in LAYOUT["packets"]:
    fields = p["fields"]
    if p["name"] == "Waypoints":
        values = {"append": 0, "count": 2, "waypoint.x": [1.5, -2.25], "waypoint.y": [0.75, 3.0],
                  "waypoint.theta": [1.571, -3.141]}
    elif p["name"] == "BootUp":
        values = {"firmware_version": 258, "robot_class": 0, "module_mask": 98302, "tick_ms": 20, "boot_count": 7}
    elif p["name"] == "Ack":
        values = {"command": 0x73, "module": 3, "status": 4}
    elif p["name"] == "Error":
        values = {"module": 5, "code": 1, "detail": 3}
    elif p["name"] == "Velocity":
        values = {"v": 0.3, "w": -0.75}
    elif p["name"] == "Mode":
        values = {"mode": 2}
    else:
        values = {"module": 2}
    case(p["name"], p["direction"], p["type"], p["name"], fields, values)

for m in LAYOUT["modules"]:
    name, mid = m["name"], m["id"]
    settings_fields = GENERAL + m["settings"]
    values = fill(settings_fields, SETTINGS.get(name, {}))
    case(camel(name) + "Settings", "report", 0x10 + mid, camel(name) + "Settings", settings_fields, values)
    case("Update" + camel(name) + "Settings", "command", 0x70 + mid, "Update" + camel(name) + "Settings",
         settings_fields, values)
    case(camel(name) + "Data", "report", 0x30 + mid, camel(name) + "Data", m["data"], fill(m["data"], DATA.get(name, {})))

# Edge cases: the smallest payloads, the largest, broadcast, and the last laser fragment.
mods = {m["name"]: m for m in LAYOUT["modules"]}
case("UltrasonicData no sensors", "report", 0x35, "UltrasonicData", mods["ultrasonic"]["data"], {"count": 0, "echo": []})
case("LaserData no ranges", "report", 0x3E, "LaserData", mods["laser"]["data"],
     {"time": 0, "scan_id": 0, "fragment": 0, "fragment_count": 1, "first_index": 0, "angle_min": 0, "angle_step": 0.01,
      "range": []})
case("LaserData last fragment", "report", 0x3E, "LaserData", mods["laser"]["data"],
     {"time": 0.02, "scan_id": 65535, "fragment": 3, "fragment_count": 4, "first_index": 273, "angle_min": -90,
      "angle_step": 0.5, "range": [0 if k % 10 == 0 else round(0.5 + 0.1 * k, 3) for k in range(88)]})
case("DepthCameraData no points", "report", 0x3F, "DepthCameraData", mods["depth_camera"]["data"],
     {"time": 1.5, "cloud_id": 1, "fragment": 0, "fragment_count": 1, "first_index": 0, "point.x": [], "point.y": [], "point.z": []})
case("RangeBearingData nothing in view", "report", 0x40, "RangeBearingData", mods["range_bearing"]["data"],
     {"time": 0, "count": 0, "barcode": [], "subject": [], "range": [], "bearing": []})
gms = next(p for p in LAYOUT["packets"] if p["name"] == "GetModuleSettings")
case("GetModuleSettings broadcast all modules", "command", 0x51, "GetModuleSettings", gms["fields"], {"module": 0}, dst=0)
wp = next(p for p in LAYOUT["packets"] if p["name"] == "Waypoints")
case("Waypoints append 25 (a full payload)", "command", 0x55, "Waypoints", wp["fields"],
     {"append": 1, "count": 25, "waypoint.x": [0.1 * k for k in range(25)], "waypoint.y": [-0.2 * k for k in range(25)],
      "waypoint.theta": [0.01 * k for k in range(25)]})
for c in cases[-1:]:
    c["fields"] = {k: ([round(x, 3) for x in v] if isinstance(v, list) else v) for k, v in c["fields"].items()}
    c["hex"] = frame("command", ROBOT, CONSOLE, 0x55, encode(wp["fields"], c["fields"])).hex()

good = frame("command", ROBOT, CONSOLE, 0x51, bytes([6]))
invalid = [
    {"name": "bad checksum", "hex": (good[:-1] + bytes([(good[-1] + 1) & 0xFF])).hex(), "reason": "bad_checksum", "receiver": ROBOT},
    {"name": "size 0", "hex": "2323050005", "reason": "bad_size", "receiver": ROBOT},
    {"name": "size 1", "hex": "232305016101", "reason": "bad_size", "receiver": ROBOT},
    {"name": "wrong destination", "hex": frame("command", 9, CONSOLE, 0x51, bytes([6])).hex(),
     "reason": "wrong_destination", "receiver": ROBOT},
    {"name": "report with a bad checksum", "hex": frame("report", CONSOLE, ROBOT, 0x02, bytes([0x51, 6, 0]))[:-1].hex() + "00",
     "reason": "bad_checksum", "receiver": CONSOLE},
]

OUT.parent.mkdir(parents=True, exist_ok=True)
OUT.write_text(json.dumps({
    "description": "Cairn protocol test vectors: whole frames with their meaning (engineering units). "
                   "Written by tests/firmware/tools/make_vectors.py from resources/protocol/cairn-robot.json; "
                   "the firmware tests build each case with the C encoder, the console tests decode them.",
    "layout": LAYOUT["layout"], "layout_version": LAYOUT["version"],
    "cases": cases, "invalid": invalid}, indent=1) + "\n")
print("wrote %d cases, %d invalid to %s" % (len(cases), len(invalid), OUT))
