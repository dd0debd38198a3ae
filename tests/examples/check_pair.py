"""Runs one numbered example twice, the C++ program and its Python twin (examples/README.md), with the
same arguments, and checks that both succeed and print the same text on stdout: every number of one
is the other's, digit for digit. stderr (timings, files written) is shown but not compared.

    check_pair.py CPP_PROGRAM PYTHON_SCRIPT [ARGS...]

Run by ctest (examples/CMakeLists.txt) with PYTHONPATH set to the build tree's Python module."""
import difflib
import re
import subprocess
import sys

NUMBER = re.compile(r"[-+]?\d+\.\d+(?:e[-+]?\d+)?")


def run(command):
    done = subprocess.run(command, capture_output=True, text=True, timeout=110)
    sys.stderr.write(done.stderr)
    if done.returncode != 0:
        sys.exit(f"check_pair: {' '.join(command)} exited with {done.returncode}:\n{done.stdout}")
    return done.stdout


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    program, script, args = argv[1], argv[2], argv[3:]
    cpp = run([program, *args])
    py = run([sys.executable, script, *args])
    numbers = NUMBER.findall(cpp)
    # An example that prints next to nothing would compare equal without showing anything.
    if len(numbers) < 10:
        sys.exit(f"check_pair: {program} printed only {len(numbers)} decimal numbers:\n{cpp}")
    if cpp != py:
        diff = difflib.unified_diff(cpp.splitlines(), py.splitlines(), "C++", "Python", lineterm="")
        sys.exit("check_pair: the C++ and the Python example print different text:\n" + "\n".join(diff))
    print(cpp, end="")
    print(f"check_pair: C++ and Python printed the same {len(cpp.splitlines())} lines ({len(numbers)} numbers)")


if __name__ == "__main__":
    main(sys.argv)
