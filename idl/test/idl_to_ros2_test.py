#!/usr/bin/env python3
"""idl_to_ros2.py on small IDL files: the type mapping written out by hand, and every construct
without a ROS 2 message form of the same layout refused with the line named.

usage: idl_to_ros2_test.py GENERATOR
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

GENERATOR = None

GOOD = """// header comment, not part of any message
module walk {
module msg {

const long SIDE_LEFT = 0;
const long SIDE_RIGHT = 1;

@final
struct Vec3 {
    double x;
    double y;
    double z;
};

// Every mapping once.
@final
struct All {
    double a_double;
    float a_float;
    short a_short;
    unsigned short a_ushort;
    long a_long;              // SIDE_LEFT or SIDE_RIGHT
    unsigned long a_ulong;
    long long a_llong;
    unsigned long long a_ullong;
    boolean a_bool;
    octet an_octet;
    string a_string;
    string<8> a_bounded_string;
    sequence<double> doubles;
    sequence<Vec3, 4> bounded_vecs;
    Vec3 nested;
    double fixed[3];
    sequence<string> names;
};

}; // module msg
}; // module walk
"""

ALL_MSG = """# Generated from t.idl; do not edit.
# Every mapping once.

int32 SIDE_LEFT=0
int32 SIDE_RIGHT=1

float64 a_double
float32 a_float
int16 a_short
uint16 a_ushort
int32 a_long  # SIDE_LEFT or SIDE_RIGHT
uint32 a_ulong
int64 a_llong
uint64 a_ullong
bool a_bool
uint8 an_octet
string a_string
string<=8 a_bounded_string
float64[] doubles
Vec3[<=4] bounded_vecs
Vec3 nested
float64[3] fixed
string[] names
"""

VEC3_MSG = "# Generated from t.idl; do not edit.\nfloat64 x\nfloat64 y\nfloat64 z\n"


def wrap(body):
    return "module walk {\nmodule msg {\n" + body + "\n};\n};\n"


class Generator(unittest.TestCase):
    def run_generator(self, text):
        d = tempfile.mkdtemp(prefix="idl_to_ros2_")
        self.addCleanup(shutil.rmtree, d)
        idl = os.path.join(d, "t.idl")
        with open(idl, "w") as f:
            f.write(text)
        header = os.path.join(d, "gen", "h.hpp")
        p = subprocess.run([sys.executable, GENERATOR, idl, "walk::msg", "walk_msgs", os.path.join(d, "ros2"), header,
                            "1.2.3"], capture_output=True, text=True)
        return p, d

    def test_every_mapping_and_the_package(self):
        p, d = self.run_generator(GOOD)
        self.assertEqual(p.returncode, 0, p.stderr)
        pkg = os.path.join(d, "ros2", "walk_msgs")
        self.assertEqual(sorted(os.listdir(os.path.join(pkg, "msg"))), ["All.msg", "Vec3.msg"])
        with open(os.path.join(pkg, "msg", "All.msg")) as f:
            self.assertEqual(f.read(), ALL_MSG)
        with open(os.path.join(pkg, "msg", "Vec3.msg")) as f:
            self.assertEqual(f.read(), VEC3_MSG)
        with open(os.path.join(pkg, "package.xml")) as f:
            xml = f.read()
        for want in ['<package format="3">', "<name>walk_msgs</name>", "<version>1.2.3</version>",
                     "<buildtool_depend>rosidl_default_generators</buildtool_depend>",
                     "<exec_depend>rosidl_default_runtime</exec_depend>",
                     "<member_of_group>rosidl_interface_packages</member_of_group>"]:
            self.assertIn(want, xml)
        with open(os.path.join(pkg, "CMakeLists.txt")) as f:
            cm = f.read()
        self.assertIn('rosidl_generate_interfaces(${PROJECT_NAME}\n  "msg/Vec3.msg"\n  "msg/All.msg"\n)', cm)
        self.assertIn("ament_package()", cm)
        with open(os.path.join(d, "gen", "h.hpp")) as f:
            h = f.read()
        # rosbag2's ros2msg form: the message, then each dependency once after its separator.
        full = ALL_MSG + "=" * 80 + "\nMSG: walk_msgs/msg/Vec3\n" + VEC3_MSG
        self.assertIn('{"All", R"walk_ros2(' + full + ')walk_ros2"}', h)
        self.assertIn('{"Vec3", R"walk_ros2(' + VEC3_MSG + ')walk_ros2"}', h)

    def test_a_removed_struct_leaves_no_stale_msg(self):
        p, d = self.run_generator(GOOD)
        self.assertEqual(p.returncode, 0, p.stderr)
        idl = os.path.join(d, "t.idl")
        with open(idl, "w") as f:
            f.write(wrap("@final\nstruct Vec3 {\n    double x;\n};"))
        q = subprocess.run([sys.executable, GENERATOR, idl, "walk::msg", "walk_msgs", os.path.join(d, "ros2"),
                            os.path.join(d, "gen", "h.hpp"), "1"], capture_output=True, text=True)
        self.assertEqual(q.returncode, 0, q.stderr)
        self.assertEqual(os.listdir(os.path.join(d, "ros2", "walk_msgs", "msg")), ["Vec3.msg"])

    def refused(self, body, words):
        p, _ = self.run_generator(wrap(body))
        self.assertNotEqual(p.returncode, 0, f"accepted: {body}")
        self.assertIn("t.idl:", p.stderr)
        for w in words:
            self.assertIn(w, p.stderr)

    def test_what_has_no_ros2_form_of_the_same_layout_is_refused(self):
        self.refused("@appendable\nstruct A {\n    double x;\n};", ["@appendable", "@final"])
        self.refused("@final\nstruct A {\n    @key long id;\n};", ["@key"])
        self.refused("struct A {\n    double x;\n};", ["not @final"])
        self.refused("enum Side { LEFT, RIGHT };", ["enum"])
        self.refused("@final\nstruct A {\n    long double x;\n};", ["long double"])
        self.refused("@final\nstruct A {\n    Unknown x;\n};", ["Unknown"])
        self.refused("@final\nstruct A {\n    double camelCase;\n};", ["camelCase", "snake_case"])
        self.refused("@final\nstruct A {\n    double bad__name;\n};", ["bad__name"])
        self.refused("@final\nstruct A {\n    sequence<double> x[2];\n};", ["array of sequences"])
        self.refused("/* block */", ["block comments"])

    def test_message_and_constant_names(self):
        p, _ = self.run_generator(wrap("@final\nstruct lower_case {\n    double x;\n};"))
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("CamelCase", p.stderr)
        p, _ = self.run_generator(wrap("const long badName = 1;\n@final\nstruct A {\n    double x;\n};"))
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("badName", p.stderr)


if __name__ == "__main__":
    GENERATOR = sys.argv.pop(1)
    unittest.main()
