"""Rewrite the build-machine paths baked into the ROS 2 wheels' exported CMake files.

The ROS 2 Jazzy message wheels on PyPI ship CMake target files (``<venv>/share/**/*.cmake``)
that name two absolute paths of the machine that built them::

    /opt/python/cp311-cp311/include/python3.11
    /opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include

CMake's generate step refuses targets whose INTERFACE_INCLUDE_DIRECTORIES do not exist, so
a rosidl package (riser_msgs) cannot be configured against the venv until both are replaced
by this interpreter's include directory and numpy's include directory.

Idempotent: a second run finds nothing to rewrite.  Usage::

    <venv>/bin/python scripts/fix_cmake_paths.py <venv>

Prints the number of files rewritten; exit code 1 when a needed local path does not exist.
"""
from __future__ import annotations

import pathlib
import re
import sys
import sysconfig

# Build-machine prefixes used by the manylinux images that built the wheels.
_PY_INCLUDE = re.compile(r"/opt/python/cp3\d+-cp3\d+t?/include/python3\.\d+t?")
_NUMPY_INCLUDE = re.compile(
    r"/opt/python/cp3\d+-cp3\d+t?/lib/python3\.\d+t?/site-packages/numpy/(?:_?core)/include"
)


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(f"usage: {argv[0]} <venv-prefix>", file=sys.stderr)
        return 2
    prefix = pathlib.Path(argv[1]).resolve()
    share = prefix / "share"
    if not share.is_dir():
        print(f"fix_cmake_paths: {share} does not exist (are the ROS wheels installed?)", file=sys.stderr)
        return 1

    import numpy  # the venv's numpy: its headers are what the generated C extension compiles against

    py_include = sysconfig.get_paths()["include"]
    np_include = numpy.get_include()
    for path in (py_include, np_include):
        if not pathlib.Path(path, "Python.h" if path == py_include else "numpy").exists():
            print(f"fix_cmake_paths: local include dir {path} lacks its headers "
                  "(install the python3-dev / Python headers)", file=sys.stderr)
            return 1

    changed = 0
    for cmake_file in share.rglob("*.cmake"):
        try:
            text = cmake_file.read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):
            continue
        if "/opt/python/" not in text:
            continue
        # numpy first: its pattern contains the Python prefix but not the include pattern.
        new = _NUMPY_INCLUDE.sub(np_include.replace("\\", "/"), text)
        new = _PY_INCLUDE.sub(py_include.replace("\\", "/"), new)
        if new != text:
            cmake_file.write_text(new, encoding="utf-8")
            changed += 1
    print(f"fix_cmake_paths: rewrote {changed} CMake file(s) under {share}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
