"""The wheel is a platform wheel (py3-none-<platform>): it carries plunge.fmu, whose shared library is
built for this platform, and that library as plunge/_binaries/libplunge.so, a plain file for auditwheel to
inspect (it cannot look into the FMU). scripts/build-wheel.sh builds the FMU, puts both into plunge/ first
and has auditwheel turn the linux_<arch> tag this builds into a manylinux one."""

from pathlib import Path

from setuptools import Distribution, setup
from setuptools.command.bdist_wheel import bdist_wheel
from setuptools.command.build_py import build_py

FMU = Path(__file__).resolve().parent / "plunge" / "plunge.fmu"
LIBRARY = Path(__file__).resolve().parent / "plunge" / "_binaries" / "libplunge.so"


class BuildWithFMU(build_py):
    """Refuses to build a package without its FMU and the FMU's library."""

    def run(self):
        for path in (FMU, LIBRARY):
            if not path.is_file():
                raise SystemExit(f"{path} is missing: build the wheel with scripts/build-wheel.sh, which "
                                 "runs `cargo build --release` and `plunge fmu` first")
        super().run()


class WithSharedLibrary(Distribution):
    """The FMU's shared library makes the package platform-specific (installed in platlib)."""

    def has_ext_modules(self):
        return True


class PlatformWheel(bdist_wheel):
    """Any Python 3, no Python ABI (the FMU is loaded with ctypes), this platform."""

    def get_tag(self):
        _, _, platform = super().get_tag()
        return "py3", "none", platform


setup(distclass=WithSharedLibrary, cmdclass={"build_py": BuildWithFMU, "bdist_wheel": PlatformWheel})
