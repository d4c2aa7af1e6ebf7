"""The README's two coupling snippets work as printed: the C one compiles against the standard's
fmi2Functions.h (-Wall -Wextra -Werror) and drives its entry, the Python one couples a cylinder through the
FMU. A user copies them first; a snippet that no longer builds would be the first thing they meet."""

import re
import subprocess
import sys

from conftest import ROOT

README = (ROOT / "README.md").read_text()


def snippet(language: str) -> str:
    blocks = re.findall(rf"```{language}\n(.*?)```", README, flags=re.S)
    assert len(blocks) == 1, f"the README has one {language} snippet, found {len(blocks)}"
    return blocks[0]


def test_the_c_snippet_compiles_and_drives_its_entry(unzipped, model_description, tmp_path):
    import fmpy

    source = tmp_path / "readme_entry.c"
    source.write_text(snippet("c"))
    exe = tmp_path / "readme_entry"
    library = unzipped / "binaries" / "linux64" / "plunge.so"
    headers = f"{fmpy.__file__.rsplit('/', 1)[0]}/c-code"
    build = subprocess.run(
        ["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", f"-I{headers}", f"-I{ROOT / 'include'}",
         f"-I{ROOT / 'examples' / 'c'}", str(source), str(library), "-o", str(exe)],
        capture_output=True, text=True,
    )
    assert build.returncode == 0, build.stderr
    run = subprocess.run(
        [str(exe), str(unzipped / "resources"), model_description.guid], capture_output=True, text=True, timeout=300
    )
    assert run.returncode == 0, run.stdout + run.stderr
    rows = [line for line in run.stdout.splitlines() if line.startswith("t = ")]
    assert len(rows) == 20
    assert rows[-1].startswith("t = 0.040 s")
    forces = [float(line.split("force.y")[1].split()[0]) for line in rows]
    assert max(forces) > 10.0, "the cylinder entered the water and felt it"
    # Without its arguments the program says nothing useful but must not crash.
    assert subprocess.run([str(exe)], capture_output=True).returncode == 1


def test_the_python_snippet_couples_a_cylinder(fmu_path, tmp_path):
    code = snippet("python")
    # Ten communication steps instead of a hundred keep the test short; nothing else is changed.
    assert "for n in range(100):" in code
    code = code.replace("for n in range(100):", "for n in range(10):")
    script = tmp_path / "readme_coupling.py"
    script.write_text(code)
    env = {"PATH": "/usr/bin:/bin", "PYTHONPATH": str(ROOT / "python"), "PLUNGE_FMU": str(fmu_path)}
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=600, env=env, cwd=ROOT)
    assert run.returncode == 0, run.stdout + run.stderr
    rows = [line for line in run.stdout.splitlines() if line.startswith("t = ")]
    assert len(rows) == 10
    penetration = [float(line.split("penetration")[1].split()[0]) for line in rows]
    assert all(b > a for a, b in zip(penetration, penetration[1:])), "the cylinder goes down into the water"
    # Bottom 2 mm above the water at 2.955 m/s: contact after 0.7 ms, then the slamming load brakes it (the
    # Greenhow & Lin entry is about 20 mm deep 9.3 ms after contact, docs/notes/impact_first_milliseconds.md).
    assert 0.015 < penetration[-1] < 0.024
