#!/usr/bin/env python3
"""walk_msgs, the ROS 2 interface package, from the structs of one IDL module.

usage: idl_to_ros2.py IDL MODULE PACKAGE OUT_DIR HEADER VERSION
  e.g. idl_to_ros2.py walk_types.idl walk::msg walk_msgs build/ros2 build/.../walk_ros2_msgs.hpp 0.1.0

Writes OUT_DIR/PACKAGE/{package.xml, CMakeLists.txt, msg/<Struct>.msg} (a package for ament and
rosidl_generate_interfaces) and HEADER, a C++ header with, per struct, the complete message
definition in rosbag2's `ros2msg` form: the struct's .msg text, then each message it depends on
(recursively, each once, in order of first use) after a line of 80 '=' and `MSG: PACKAGE/msg/Dep`
(ros2/rosbag2 docs/message_definition_encoding.md).

The IDL subset is the one walk_types.idl uses, and anything outside it is an error naming the line:
modules, `const` integers, `@final` structs of members `T name;`, `T name[N];`, `sequence<T>`,
`sequence<T, N>`, `string`, `string<N>`. Types map to ROS 2 as the ROS 2 IDL mapping defines them
(design.ros2.org, "Interface definition using .msg / .idl"), so the CDR layout is the same:
double float64, float float32, short int16, unsigned short uint16, long int32, unsigned long uint32,
long long int64, unsigned long long uint64, boolean bool, octet uint8, char char, string string,
sequence<T> T[], sequence<T, N> T[<=N], T x[N] T[N], a struct of the module its message name.
A module-level constant is declared in every message one of whose member comments names it.
Comments are carried over as .msg comments.
"""
import os
import re
import sys

PRIMITIVES = {
    "double": "float64", "float": "float32",
    "short": "int16", "unsigned short": "uint16",
    "long": "int32", "unsigned long": "uint32",
    "long long": "int64", "unsigned long long": "uint64",
    "int8": "int8", "uint8": "uint8", "int16": "int16", "uint16": "uint16",
    "int32": "int32", "uint32": "uint32", "int64": "int64", "uint64": "uint64",
    "boolean": "bool", "octet": "uint8", "char": "char", "string": "string",
}
# ROS 2 naming rules (design.ros2.org, "Interface definition"): message names CamelCase, field
# names lower snake_case without a double or trailing underscore, constants upper snake_case.
MSG_NAME = re.compile(r"^[A-Z][A-Za-z0-9]*$")
FIELD_NAME = re.compile(r"^[a-z](?:[a-z0-9]|_(?!_))*(?<!_)$")
CONST_NAME = re.compile(r"^[A-Z](?:[A-Z0-9]|_(?!_))*(?<!_)$")
SEPARATOR = "=" * 80
TYPE_RE = r"(?:unsigned\s+)?(?:long\s+long|long|short)|sequence\s*<[^>]*>|string\s*<\s*\d+\s*>|[A-Za-z_][A-Za-z0-9_:]*"
MEMBER = re.compile(r"^(" + TYPE_RE + r")\s+([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[\s*(\d+)\s*\])?\s*;$")
CONST = re.compile(r"^const\s+(" + TYPE_RE + r")\s+([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(-?\d+)\s*;$")


class IdlError(Exception):
    pass


def split_comment(line):
    code, _, comment = line.partition("//")
    return code.strip(), comment.strip() if "//" in line else None


def parse(path, module):
    """Structs and constants of `module` ("a::b"), in file order."""
    want = module.split("::")
    stack, structs, consts = [], [], []
    current = None          # the struct being read: {"name", "comments", "members"}
    pending = []            # comment lines just before a struct
    annotations = []
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    for number, raw in enumerate(lines, 1):
        where = f"{path}:{number}"
        if "/*" in raw:
            raise IdlError(f"{where}: block comments are not supported")
        code, comment = split_comment(raw)
        if not code:
            if comment is not None and current is None:
                pending.append(comment)
            elif comment is None:
                pending = []
            continue
        inside = stack == want
        m = re.match(r"^module\s+([A-Za-z_][A-Za-z0-9_]*)\s*\{$", code)
        if m:
            stack.append(m.group(1))
            pending = []
            continue
        if code in ("};", "}"):
            if current is not None:
                structs.append(current)
                current = None
            elif stack:
                stack.pop()
            else:
                raise IdlError(f"{where}: unbalanced '}}'")
            pending = []
            continue
        if code.startswith("@"):
            if code != "@final":
                raise IdlError(f"{where}: annotation {code}: only @final structs (plain XCDR1, as ROS 2's CDR) "
                               "have the layout of a ROS 2 message")
            annotations.append(code)
            continue
        if not inside:
            continue
        m = re.match(r"^struct\s+([A-Za-z_][A-Za-z0-9_]*)\s*\{$", code)
        if m:
            if current is not None:
                raise IdlError(f"{where}: nested struct definitions are not supported")
            if "@final" not in annotations:
                raise IdlError(f"{where}: struct {m.group(1)} is not @final")
            annotations = []
            current = {"name": m.group(1), "idl": os.path.basename(path), "comments": [c for c in pending if c], "members": []}
            pending = []
            continue
        if current is None:
            m = CONST.match(code)
            if not m:
                raise IdlError(f"{where}: not supported here: '{code}' (expected module, const, @final struct)")
            consts.append({"type": " ".join(m.group(1).split()), "name": m.group(2), "value": m.group(3),
                           "comment": comment})
            pending = []
            continue
        m = MEMBER.match(code)
        if not m:
            raise IdlError(f"{where}: not a member 'TYPE name;' or 'TYPE name[N];': '{code}'")
        current["members"].append({"type": " ".join(m.group(1).split()), "name": m.group(2), "array": m.group(3),
                                   "comment": comment, "where": where})
    if current is not None or stack:
        raise IdlError(f"{path}: unterminated struct or module")
    if not structs:
        raise IdlError(f"{path}: no struct in module {module}")
    return structs, consts


def ros_type(idl_type, structs_by_name, where):
    """(ROS 2 base type, array suffix, name of a message it depends on or None)."""
    m = re.match(r"^sequence\s*<\s*(.+?)\s*(?:,\s*(\d+)\s*)?>$", idl_type)
    if m:
        base, _, dep = ros_type(m.group(1), structs_by_name, where)
        return base, f"[<={m.group(2)}]" if m.group(2) else "[]", dep
    m = re.match(r"^string\s*<\s*(\d+)\s*>$", idl_type)
    if m:
        return f"string<={m.group(1)}", "", None
    if idl_type in PRIMITIVES:
        return PRIMITIVES[idl_type], "", None
    if idl_type in structs_by_name:
        return idl_type, "", idl_type
    raise IdlError(f"{where}: type '{idl_type}' has no ROS 2 mapping here (not a primitive nor a struct of the "
                   "module defined before)")


def msg_text(struct, structs_by_name, consts, package):
    """The .msg text of one struct and the messages it uses directly."""
    out, deps = [f"# Generated from {struct['idl']}; do not edit."], []
    for c in struct["comments"]:
        out.append(f"# {c}".rstrip())
    if struct["comments"]:
        out.append("")
    named = [c for c in consts if any(c["name"] in (mb["comment"] or "") for mb in struct["members"])]
    for c in named:
        if c["type"] not in PRIMITIVES or c["type"] == "string":
            raise IdlError(f"constant {c['name']}: type {c['type']} is not an integer")
        line = f"{PRIMITIVES[c['type']]} {c['name']}={c['value']}"
        out.append(line + (f"  # {c['comment']}" if c["comment"] else ""))
    if named:
        out.append("")
    for mb in struct["members"]:
        if not FIELD_NAME.match(mb["name"]):
            raise IdlError(f"{mb['where']}: member '{mb['name']}' is not a ROS 2 field name (lower snake_case)")
        base, suffix, dep = ros_type(mb["type"], structs_by_name, mb["where"])
        if mb["array"]:
            if suffix:
                raise IdlError(f"{mb['where']}: an array of sequences has no ROS 2 form")
            suffix = f"[{mb['array']}]"
        if dep and dep not in deps:
            deps.append(dep)
        line = f"{base}{suffix} {mb['name']}"
        out.append(line + (f"  # {mb['comment']}" if mb["comment"] else ""))
    return "\n".join(out) + "\n", deps


def write_if_changed(path, text):
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def package_xml(package, version, idl_name):
    return f"""<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- Generated from {idl_name}; do not edit. -->
<package format="3">
  <name>{package}</name>
  <version>{version}</version>
  <description>Topic types of the walking controller (trajectory-free linear MPC), generated from {idl_name}: the same CDR layout as the controller's own DDS types.</description>
  <maintainer email="maintainers@example.invalid">walk maintainers</maintainer>
  <license>Unspecified</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
"""


def package_cmake(package, names, idl_name):
    files = "\n".join(f'  "msg/{n}.msg"' for n in names)
    return f"""# Generated from {idl_name}; do not edit.
cmake_minimum_required(VERSION 3.8)
project({package})

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${{PROJECT_NAME}}
{files}
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
"""


def header(package, full, idl_name):
    delim = "walk_ros2"
    entries = []
    for name, text in full:
        if f"){delim}\"" in text:
            raise IdlError(f"{name}: the definition contains the raw string delimiter ){delim}\"")
        entries.append(f'    {{"{name}", R"{delim}({text}){delim}"}},')
    body = "\n".join(entries)
    return f"""// Generated from {idl_name} by idl/idl_to_ros2.py; do not edit.
#pragma once
#include <cstddef>
namespace walk::msg {{
/// One message of the ROS 2 interface package `{package}`: its name (`{package}/msg/<name>`) and its
/// complete definition in rosbag2's `ros2msg` form (the .msg text, then every message it uses).
struct Ros2MsgDefinition {{
  const char* name;
  const char* definition;
}};
inline constexpr const char* kRos2Package = "{package}";
inline constexpr Ros2MsgDefinition kRos2MsgDefinitions[] = {{
{body}
}};
inline constexpr std::size_t kRos2MsgDefinitionCount = sizeof(kRos2MsgDefinitions) / sizeof(kRos2MsgDefinitions[0]);
}}  // namespace walk::msg
"""


def main(argv):
    if len(argv) != 7:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    idl, module, package, out_dir, header_path, version = argv[1:]
    idl_name = os.path.basename(idl)
    try:
        structs, consts = parse(idl, module)
        by_name = {}
        texts = {}
        for s in structs:
            if not MSG_NAME.match(s["name"]):
                raise IdlError(f"struct '{s['name']}' is not a ROS 2 message name (CamelCase)")
            for c in consts:
                if not CONST_NAME.match(c["name"]):
                    raise IdlError(f"constant '{c['name']}' is not a ROS 2 constant name (UPPER_SNAKE)")
            texts[s["name"]] = msg_text(s, by_name, consts, package)
            by_name[s["name"]] = s
    except (IdlError, OSError) as e:
        print(f"idl_to_ros2: {e}", file=sys.stderr)
        return 1

    pkg_dir = os.path.join(out_dir, package)
    msg_dir = os.path.join(pkg_dir, "msg")
    os.makedirs(msg_dir, exist_ok=True)
    names = [s["name"] for s in structs]
    for stale in os.listdir(msg_dir):
        if stale.endswith(".msg") and stale[:-4] not in names:
            os.remove(os.path.join(msg_dir, stale))
    for n in names:
        write_if_changed(os.path.join(msg_dir, n + ".msg"), texts[n][0])
    write_if_changed(os.path.join(pkg_dir, "package.xml"), package_xml(package, version, idl_name))
    write_if_changed(os.path.join(pkg_dir, "CMakeLists.txt"), package_cmake(package, names, idl_name))

    full = []
    for n in names:
        order, todo = [], list(texts[n][1])
        while todo:  # depth first, each dependency once, in order of first use
            d = todo.pop(0)
            if d in order:
                continue
            order.append(d)
            todo = [x for x in texts[d][1] if x not in order] + todo
        text = texts[n][0]
        for d in order:
            text += f"{SEPARATOR}\nMSG: {package}/msg/{d}\n{texts[d][0]}"
        full.append((n, text))
    os.makedirs(os.path.dirname(os.path.abspath(header_path)), exist_ok=True)
    write_if_changed(header_path, header(package, full, idl_name))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
