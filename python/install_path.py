"""Makes `import synth` work without PYTHONPATH: writes synth.pth, naming the build's python
directory, into this interpreter's site directory (run by `cmake --install build`).

The user site directory (~/.local/lib/python3.X/site-packages, root's too) needs no
privileges and is read by every new interpreter of that version; inside a virtual environment,
which ignores it, the environment's own site-packages is used instead."""

import os
import site
import sys
import sysconfig


def site_directory():
    in_venv = sys.prefix != getattr(sys, "base_prefix", sys.prefix)
    if site.ENABLE_USER_SITE and not in_venv:
        return site.getusersitepackages()
    return sysconfig.get_path("purelib")


def main():
    if len(sys.argv) != 2 or not os.path.isfile(os.path.join(sys.argv[1], "synth", "__init__.py")):
        sys.exit("usage: install_path.py BUILD/python (the directory that holds synth/)")
    package_parent = os.path.abspath(sys.argv[1])
    directory = site_directory()
    os.makedirs(directory, exist_ok=True)
    path = os.path.join(directory, "synth.pth")
    with open(path, "w", encoding="utf-8") as pth:
        pth.write(package_parent + "\n")
    print(f"-- Installing: {path} (import synth from {package_parent}, for {sys.executable})")


if __name__ == "__main__":
    main()
