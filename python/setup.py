"""Builds the Rust library and bundles it in the package (the metadata is in pyproject.toml).

The build step runs `cargo build --release --lib` on the repository root and copies
`libgraspforce.so` into the built package, so the wheel carries the library and imports without
a Rust toolchain. Cargo's target directory is $CARGO_TARGET_DIR if set (cargo reads it too), else
the repository's `target/`: a build that is already up to date costs no compilation.
"""

import os
import re
import shutil
import subprocess
from pathlib import Path

from setuptools import setup
from setuptools.command.bdist_wheel import bdist_wheel
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

ROOT = Path(__file__).resolve().parent.parent
LIBRARY = "libgraspforce.so"


def crate_version():
    manifest = (ROOT / "Cargo.toml").read_text()
    package = manifest[manifest.index("[package]") :]
    return re.search(r'^version = "([^"]+)"', package, re.M).group(1)


class BuildWithLibrary(build_py):
    """build_py, then cargo, then the library copied next to the package's modules."""

    def run(self):
        super().run()
        cargo = os.environ.get("CARGO", "cargo")
        subprocess.run([cargo, "build", "--release", "--lib", "--manifest-path", str(ROOT / "Cargo.toml")], check=True)
        target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
        if not target.is_absolute():
            target = ROOT / target
        destination = Path(self.build_lib) / "graspforce"
        destination.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(target / "release" / LIBRARY, destination / LIBRARY)


class NativeDistribution(Distribution):
    """The wheel holds a shared library: it is not pure Python."""

    def has_ext_modules(self):
        return True


class PlatformWheel(bdist_wheel):
    """Tagged for this platform and any Python 3: the library is loaded by ctypes, not built
    against the interpreter's ABI."""

    def get_tag(self):
        return ("py3", "none", super().get_tag()[2])


setup(
    version=crate_version(),
    cmdclass={"build_py": BuildWithLibrary, "bdist_wheel": PlatformWheel},
    distclass=NativeDistribution,
)
