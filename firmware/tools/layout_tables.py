#!/usr/bin/env python3
"""Writes the firmware's payload layout tables from the layout file.

    layout_tables.py LAYOUT_JSON OUT_DIR

reads resources/protocol/cairn-robot.json (the one description of the wire format,
which the console decodes by) and writes OUT_DIR/cr_layout_tables.{h,c}: for every
module its settings and data layouts, cr_<module>_settings_layout and
cr_<module>_data_layout, for every packet of the file its layout
cr_<packet>_layout (BootUp -> cr_boot_up_layout), and the packets by header and type
(cr_packet_entries, which cr_packet_layout() searches). The build runs it (firmware/
CMakeLists.txt); a port to an MCU toolchain without CMake runs it once and compiles
the two files with the rest of firmware/core.

The tables are the cr_field rows of cr_layout.h (CR_FIELD, CR_FIELD_RANGE, ...), in the
file's order; the offsets still come from offsetof() on the firmware's C structs, so a
C member that the rules below do not find is a compile error, not a wrong byte.

Where the C side needs what the file does not say, a fixed rule decides:

1. Structs. Module settings and data: cr_<module>_settings, cr_<module>_data (in
   mod_<module>.h). A packet: cr_<packet in snake_case>_payload (cr_packets.h). The
   elements of a group (depth points, waypoints) are reached through the group's array
   member, so their struct needs no name here.
2. Members. A field without a unit is the member of its name. A field with a unit is
   <name>_<suffix>, the suffix naming the raw unit (unit and power-of-ten scale, table
   SUFFIX_TABLE: V at 1e-3 is "mv", m at 1e-4 "tenth_mm", deg at 1e-7 "e7"), unless the
   name already ends in _<suffix> (tick_ms). A unit and scale missing from SUFFIX_TABLE is
   an error: add the raw unit's suffix there.
3. Array lengths. A counted array ("count": "<field>") takes its length from that
   field's member; an array or group filling the rest of the payload ("count": "rest")
   from the u16 member <name>_count (range_count, point_count), which the wire does
   not carry.
4. Ranges. min/max, given in engineering units, become the raw range
   ceil(min / scale) .. floor(max / scale) (f32: min .. max as they stand). What the
   robot decodes (module settings and commands) is also held to an enum's smallest and
   largest key; reports and module data are only encoded and get no range from an enum.
"""

import json
import os
import sys
from decimal import Decimal

# unit, power-of-ten scale -> the suffix of the C member holding the raw value.
SUFFIX_TABLE = """
    %      0  percent     A     -1  dA          A     -3  ma        Ah   -3  mah
    V     -3  mv          deg   -2  cdeg        deg   -7  e7        deg/s 0  dps
    degC   0  c           g      0  g           m      0  m         m    -2  cm
    m     -3  mm          m     -4  tenth_mm    m/s   -3  mm_s      m/s^2 -3 mm_s2
    ms     0  ms          rad   -3  mrad        rad   -4  tenth_mrad
    rad/s -3  mrad_s      s     -3  ms          uT    -1  tenth_ut  us    0  us
"""
_words = SUFFIX_TABLE.split()
SUFFIXES = {(_words[i], int(_words[i + 1])): _words[i + 2] for i in range(0, len(_words), 3)}

TYPES = {"u8": "CR_T_U8", "i8": "CR_T_I8", "u16": "CR_T_U16", "i16": "CR_T_I16",
         "u32": "CR_T_U32", "i32": "CR_T_I32", "f32": "CR_T_F32"}


class LayoutError(Exception):
    pass


def snake(camel):
    out = ""
    for i, c in enumerate(camel):
        if c.isupper() and i > 0:
            out += "_"
        out += c.lower()
    return out


def exponent(field, where):
    """The field's scale as a power of ten (0 without a scale)."""
    if "scale" not in field:
        return 0
    sign, digits, exp = Decimal(field["scale"]).normalize().as_tuple()
    if sign or digits != (1,):
        raise LayoutError("%s: scale %s is not a power of ten" % (where, field["scale"]))
    return exp


def member(field, where):
    name = field["name"]
    if "unit" not in field:
        return name
    key = (field["unit"], exponent(field, where))
    if key not in SUFFIXES:
        raise LayoutError("%s: no C member suffix for unit %r at scale 1e%d: add it to SUFFIX_TABLE in %s"
                          % (where, key[0], key[1], os.path.basename(__file__)))
    suffix = SUFFIXES[key]
    return name if name.endswith("_" + suffix) else name + "_" + suffix


def literal_int(v):
    v = int(v)
    return "%dL" % v if abs(v) > 65535 else "%d" % v


def literal_float(v):
    text = str(v)
    if "." not in text and "e" not in text.lower():
        text += ".0"
    return text + "f"


def raw_range(field, exp, decoded, where):
    """(lo, hi) as C literals, or None when the field has no range."""
    if "min" in field or "max" in field:
        if "min" not in field or "max" not in field:
            raise LayoutError("%s: give both min and max" % where)
        if field["type"] == "f32":
            return literal_float(field["min"]), literal_float(field["max"])
        scale = Decimal(10) ** exp
        lo = (Decimal(field["min"]) / scale).to_integral_value(rounding="ROUND_CEILING")
        hi = (Decimal(field["max"]) / scale).to_integral_value(rounding="ROUND_FLOOR")
        return literal_int(lo), literal_int(hi)
    if decoded and "enum" in field:
        keys = sorted(int(k) for k in field["enum"])
        return literal_int(keys[0]), literal_int(keys[-1])
    return None


class Writer:
    def __init__(self):
        self.lines = []

    def fields(self, struct, table, fields, decoded, where, element_of=None):
        """Emits the table `table` of the fields of struct `struct` and returns its name.
        element_of: the array member of struct whose elements hold the fields (a group)."""
        if not fields:
            raise LayoutError("%s: no fields" % where)
        names = {f["name"]: f for f in fields}
        groups = []
        rows = []
        for f in fields:
            at = where + "." + f["name"]
            if "fields" in f:
                m = f["name"]
                inner = self.fields(struct, "%s_%s_fields" % (table[:-len("_fields")], m), f["fields"], decoded, at,
                                    element_of=m)
                groups.append(inner)
                if f.get("count") == "rest":
                    rows.append('CR_GROUP_REST(%s, %s, "%s", %s_count, %s, %d)'
                                % (struct, m, f["name"], f["name"], inner, len(f["fields"])))
                elif f.get("count") in names:
                    rows.append('CR_GROUP_COUNTED(%s, %s, "%s", %s, %s, %d)'
                                % (struct, m, f["name"], member(names[f["count"]], at), inner, len(f["fields"])))
                else:
                    raise LayoutError("%s: a group needs \"count\": \"rest\" or an earlier field" % at)
                continue
            if f.get("type") not in TYPES:
                raise LayoutError("%s: unknown type %r" % (at, f.get("type")))
            t, exp, m = TYPES[f["type"]], exponent(f, at), member(f, at)
            rng = raw_range(f, exp, decoded, at)
            count = f.get("count")
            if element_of is not None:
                if rng or count:
                    raise LayoutError("%s: a group member with a range or a count is not supported" % at)
                rows.append('CR_ELEMENT_FIELD(%s, %s, %s, "%s", %s, %d)' % (struct, element_of, m, f["name"], t, exp))
            elif count == "rest":
                if rng:
                    raise LayoutError("%s: an array with a range is not supported" % at)
                rows.append('CR_ARRAY_REST(%s, %s, "%s", %s, %d, %s_count)' % (struct, m, f["name"], t, exp, f["name"]))
            elif count is not None:
                if count not in names or rng:
                    raise LayoutError("%s: count %r is no earlier field (or the array has a range)" % (at, count))
                rows.append('CR_ARRAY_COUNTED(%s, %s, "%s", %s, %d, %s)'
                            % (struct, m, f["name"], t, exp, member(names[count], at)))
            elif rng and f["type"] == "f32":
                rows.append('CR_FIELD_F32_RANGE(%s, %s, "%s", %s, %s)' % (struct, m, f["name"], rng[0], rng[1]))
            elif rng:
                rows.append('CR_FIELD_RANGE(%s, %s, "%s", %s, %d, %s, %s)' % (struct, m, f["name"], t, exp, rng[0], rng[1]))
            else:
                rows.append('CR_FIELD(%s, %s, "%s", %s, %d)' % (struct, m, f["name"], t, exp))
        self.lines.append("static const cr_field %s[] = {" % table)
        self.lines.extend("    %s," % r for r in rows)
        self.lines.append("};")
        return table


def generate(layout, source_name):
    w = Writer()
    declarations = []
    definitions = []
    module_names = []
    for m in layout["modules"]:
        name = m["name"]
        module_names.append(name)
        w.lines.append("")
        w.lines.append("/* %s (module %d) */" % (name, m["id"]))
        for part, decoded in (("settings", True), ("data", False)):
            table = w.fields("cr_%s_%s" % (name, part), "%s_%s_fields" % (name, part), m.get(part, []), decoded,
                             "%s.%s" % (name, part))
            var = "cr_%s_%s_layout" % (name, part)
            declarations.append("extern const cr_layout %s;" % var)
            w.lines.append('const cr_layout %s = CR_LAYOUT("%s", %s);' % (var, name, table))
    w.lines.append("")
    w.lines.append("/* packets that belong to no module */")
    entries = []
    for p in layout["packets"]:
        s = snake(p["name"])
        decoded = p["direction"] == "command"
        table = w.fields("cr_%s_payload" % s, "%s_fields" % s, p["fields"], decoded, p["name"])
        var = "cr_%s_layout" % s
        declarations.append("extern const cr_layout %s;" % var)
        w.lines.append('const cr_layout %s = CR_LAYOUT("%s", %s);' % (var, p["name"], table))
        entries.append("    {%s, %d, &%s}," % ("CR_HEADER_COMMAND" if decoded else "CR_HEADER_REPORT", p["type"], var))
    w.lines.append("")
    w.lines.append("const cr_packet_entry cr_packet_entries[] = {")
    w.lines.extend(entries)
    w.lines.append("};")
    w.lines.append("const uint8_t cr_packet_entry_count = %d;" % len(entries))
    declarations.append("/* The packets above by header (CR_HEADER_REPORT, CR_HEADER_COMMAND) and type. */")
    declarations.append("extern const cr_packet_entry cr_packet_entries[];")
    declarations.append("extern const uint8_t cr_packet_entry_count;")

    banner = ("/* Generated by firmware/tools/layout_tables.py from %s: do not edit.\n"
              " * The payload layouts of every module and packet (cr_layout.h). */\n" % source_name)
    header = [banner.rstrip("\n"), "#ifndef CR_LAYOUT_TABLES_H", "#define CR_LAYOUT_TABLES_H", "",
              '#include "cr_layout.h"', "", "#ifdef __cplusplus", 'extern "C" {', "#endif", ""]
    header += declarations
    header += ["", "#ifdef __cplusplus", "}", "#endif", "#endif", ""]
    source = [banner.rstrip("\n"), '#include "cr_layout_tables.h"', "", '#include "cr_packets.h"',
              '#include "cr_protocol.h"']
    source += ['#include "modules/mod_%s.h"' % n for n in module_names]
    source += w.lines + [""]
    return "\n".join(header), "\n".join(source)


def write_if_changed(path, text):
    try:
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return
    except OSError:
        pass
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: layout_tables.py LAYOUT_JSON OUT_DIR\n")
        return 2
    with open(argv[1], encoding="utf-8") as f:
        layout = json.load(f, parse_float=Decimal)
    try:
        header, source = generate(layout, os.path.basename(argv[1]))
    except LayoutError as e:
        sys.stderr.write("layout_tables.py: %s: %s\n" % (argv[1], e))
        return 1
    os.makedirs(argv[2], exist_ok=True)
    write_if_changed(os.path.join(argv[2], "cr_layout_tables.h"), header)
    write_if_changed(os.path.join(argv[2], "cr_layout_tables.c"), source)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
