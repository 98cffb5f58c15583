#!/usr/bin/python3
"""ros2/idl/ros2_msgs.idl against ROS 2's own conversion of the .msg files.

GIVEN the ROS 2 Humble .msg files in ros2/interfaces/ (as ROS 2 ships them) and the project's
own interface package ros2/fdi_msgs, WHEN Debian's rosidl (msg2idl.py, what ROS 2's build runs)
converts each to IDL, THEN every struct of ros2_msgs.idl is one it makes, renamed the way ROS 2's
middleware names it on DDS (pkg::msg::T -> pkg::msg::dds_::T_), with the same fields, types and
order, typedefs resolved; every constant of ros2_msgs.idl (module T_Constants) has rosidl's value;
and every message of fdi_msgs, with every one of its constants, is in ros2_msgs.idl.
usage: idl_matches_rosidl.py SOURCE_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

MSG2IDL = "/usr/libexec/rosidl/msg2idl.py"


def strip_comments(text):
    text = re.sub(r"@verbatim\s*\(language=\"comment\",\s*text=(\s*\"(?:[^\"\\]|\\.)*\")+\s*\)", "", text)
    text = re.sub(r"@default\s*\([^)]*\)", "", text)
    text = re.sub(r"//[^\n]*", "", text)
    return re.sub(r"/\*.*?\*/", "", text, flags=re.S)


def parse(text):
    """({qualified struct name: [(type, name)]}, {qualified constant: (type, value)}), typedefs
    resolved; module nesting tracked."""
    text = strip_comments(text)
    tokens = re.findall(r"::|[A-Za-z_][A-Za-z_0-9]*|\d+|[{}\[\];<>,=]|\"[^\"]*\"|\S", text)
    structs, typedefs, consts, scope = {}, {}, {}, []
    i = 0

    def qual(name):
        return "::".join(scope + [name])

    def resolve(t):
        if t in typedefs:
            return typedefs[t]
        for k in range(len(scope), -1, -1):
            q = "::".join(scope[:k] + [t])
            if q in typedefs:
                return typedefs[q]
        return t

    def read_type(j):
        # a type: a (possibly qualified) name, or sequence<T>
        if tokens[j] == "sequence":
            inner, j = read_type(j + 2)  # sequence <
            assert tokens[j] == ">", tokens[j - 3:j + 3]
            return "sequence<" + inner + ">", j + 1
        name = tokens[j]
        j += 1
        while tokens[j] == "::":
            name += "::" + tokens[j + 1]
            j += 2
        return resolve(name), j

    def read_dims(j):
        # array bounds after a name: [N][M]...
        dims = ""
        while tokens[j] == "[":
            dims += "[" + tokens[j + 1] + "]"
            j += 3
        return dims, j

    while i < len(tokens):
        t = tokens[i]
        if t == "#include":
            i += 1
        elif t == "#":
            i += 2  # '#', 'include', then the string
        elif t == "module":
            scope.append(tokens[i + 1])
            i += 3  # module NAME {
        elif t == "}":
            if scope:
                scope.pop()
            i += 1
            if i < len(tokens) and tokens[i] == ";":
                i += 1
        elif t == "typedef":
            ty, i = read_type(i + 1)
            name = tokens[i]
            dims, i = read_dims(i + 1)
            typedefs[qual(name)] = ty + dims
            i += 1  # ;
        elif t == "const":
            ty, i = read_type(i + 1)
            name = tokens[i]
            assert tokens[i + 1] == "=", tokens[i - 2:i + 3]
            i += 2
            value = ""
            while tokens[i] != ";":
                value += tokens[i]
                i += 1
            consts[qual(name)] = (ty, value)
            i += 1
        elif t == "struct":
            name = tokens[i + 1]
            i += 3  # struct NAME {
            fields = []
            while tokens[i] != "}":
                ty, i = read_type(i)
                fname = tokens[i]
                dims, i = read_dims(i + 1)
                fields.append((ty + dims, fname))
                i += 1  # ;
            structs[qual(name)] = fields
            i += 2  # } ;
        else:
            i += 1
    return structs, consts


def ros2_dds_name(qualified):
    """pkg::msg::T -> pkg::msg::dds_::T_ (ROS 2's middleware's name on DDS)."""
    parts = qualified.split("::")
    if len(parts) == 3 and parts[1] == "msg":
        return "::".join([parts[0], "msg", "dds_", parts[2] + "_"])
    if len(parts) == 4 and parts[1] == "msg" and parts[2].endswith("_Constants"):  # pkg::msg::T_Constants::C
        return "::".join([parts[0], "msg", "dds_", parts[2], parts[3]])
    return qualified


def rename_types(ty):
    return re.sub(r"[A-Za-z_0-9]+::msg::[A-Za-z_0-9]+", lambda m: ros2_dds_name(m.group(0)), ty)


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    src = sys.argv[1]
    if not os.path.exists(MSG2IDL):
        print(f"FAIL: no {MSG2IDL}: install rosidl-tools python3-rosidl python3-catkin-pkg python3-empy (scripts/bootstrap.sh)")
        return 1
    ours, our_consts = parse(open(os.path.join(src, "ros2/idl/ros2_msgs.idl")).read())
    theirs, their_consts, own = {}, {}, set()
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copytree(os.path.join(src, "ros2/interfaces"), os.path.join(tmp, "interfaces"))
        # the project's own package, converted as a ROS 2 workspace would (package.xml beside msg/)
        shutil.copytree(os.path.join(src, "ros2/fdi_msgs"), os.path.join(tmp, "interfaces", "fdi_msgs"))
        for pkg in sorted(os.listdir(os.path.join(tmp, "interfaces"))):
            pdir = os.path.join(tmp, "interfaces", pkg)
            if not os.path.isdir(os.path.join(pdir, "msg")):
                continue
            for msg in sorted(os.listdir(os.path.join(pdir, "msg"))):
                if not msg.endswith(".msg"):
                    continue
                r = subprocess.run(["/usr/bin/python3", MSG2IDL, "msg/" + msg], cwd=pdir, capture_output=True, text=True)
                if r.returncode != 0:
                    print(f"FAIL: msg2idl {pkg}/msg/{msg}: {r.stderr.strip()[-400:]}")
                    return 1
                idl = open(os.path.join(pdir, "msg", msg[:-4] + ".idl")).read()
                structs, consts = parse(idl)
                for name, fields in structs.items():
                    theirs[ros2_dds_name(name)] = [(rename_types(t), f) for t, f in fields]
                    if pkg == "fdi_msgs":
                        own.add(ros2_dds_name(name))
                for name, value in consts.items():
                    their_consts[ros2_dds_name(name)] = value
                    if pkg == "fdi_msgs":
                        own.add(ros2_dds_name(name))
    fail = 0
    for name, fields in sorted(ours.items()):
        if name not in theirs:
            print(f"FAIL {name}: no such message in ros2/interfaces (rosidl made: {', '.join(sorted(theirs))})")
            fail = 1
        elif theirs[name] != fields:
            print(f"FAIL {name}:\n  ours:   {fields}\n  rosidl: {theirs[name]}")
            fail = 1
        else:
            print(f"ok   {name}: {len(fields)} fields as rosidl converts the .msg")
    for name, value in sorted(our_consts.items()):
        if their_consts.get(name) != value:
            print(f"FAIL constant {name} = {value}: rosidl has {their_consts.get(name)}")
            fail = 1
    missing = sorted(n for n in own if n not in ours and n not in our_consts)
    if missing:
        print(f"FAIL fdi_msgs has what ros2_msgs.idl lacks: {', '.join(missing)}")
        fail = 1
    print(f"ok   {len(our_consts)} constants as rosidl converts them; fdi_msgs: {len(own)} messages and constants, all in ros2_msgs.idl")
    if len(ours) < 8:
        print(f"FAIL only {len(ours)} structs parsed from ros2_msgs.idl")
        fail = 1
    return fail


sys.exit(main())
