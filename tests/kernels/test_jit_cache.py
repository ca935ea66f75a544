"""numba's cache folder named by the kernels' sources (slosh_cli/kernels/jit_cache.py): numba
itself notices a change in a kernel's own file only, not in a kernel it calls from another file
or a constant it reads from one (numba issue #1833)."""

from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

from slosh_cli.kernels import jit_cache as jc

PKG = jc.PACKAGE


def _module_file(name: str) -> str | None:
    """The file (relative to the package) of a dotted slosh_cli module or package."""
    rel = Path(*name.split(".")[1:])
    if (PKG / rel).with_suffix(".py").is_file():
        return rel.with_suffix(".py").as_posix()
    if (PKG / rel / "__init__.py").is_file():
        return (rel / "__init__.py").as_posix()
    return None


def _slosh_imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("slosh_cli"):
            for a in node.names:  # `from pkg import module` imports the module
                out.add(_module_file(f"{node.module}.{a.name}") or _module_file(node.module))
        elif isinstance(node, ast.Import):
            out |= {_module_file(a.name) for a in node.names if a.name.startswith("slosh_cli")}
    return out - {None}


def _defines_kernels(path: Path) -> bool:
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.FunctionDef):
            for d in node.decorator_list:
                f = d.func if isinstance(d, ast.Call) else d
                if getattr(f, "id", getattr(f, "attr", None)) in ("njit", "jit"):
                    return True
    return False


def test_the_sources_are_every_kernel_module_and_what_they_import():
    """Every module of the package that defines a numba kernel is a kernel module, and every
    slosh module a kernel module imports is among the sources: a new kernel, or a new import of
    one, fails here until the digest covers it."""
    kernels = {p.relative_to(PKG).as_posix() for p in PKG.rglob("*.py") if _defines_kernels(p)}
    assert kernels == set(jc.KERNEL_MODULES)
    for rel in jc.KERNEL_MODULES:
        missing = _slosh_imports(PKG / rel) - set(jc.SOURCES)
        assert not missing, (rel, missing)
    assert all((PKG / rel).is_file() for rel in jc.SOURCES)


def test_a_change_in_any_source_names_another_folder(tmp_path):
    """The digest of a copy of the sources is the package's; it changes when a file changes
    that numba alone would not follow (the allocation polygon, read by alloc_lp; the callee
    module alloc_lp, called by compiled.march_steps), and not for a file outside the sources."""
    for rel in jc.SOURCES:
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(PKG / rel, tmp_path / rel)
    base = jc.digest(tmp_path)
    assert base == jc.digest(PKG)
    (tmp_path / "constants.py").write_text("X = 1\n")
    assert jc.digest(tmp_path) == base
    for rel in ("vessel/allocation.py", "kernels/alloc_lp.py"):
        text = (tmp_path / rel).read_text()
        (tmp_path / rel).write_text(text + "\n# changed\n")
        assert jc.digest(tmp_path) != base, rel
        (tmp_path / rel).write_text(text)
        assert jc.digest(tmp_path) == base


def test_the_folder_follows_the_environment(tmp_path):
    """Default: under the package's __pycache__ (writable here); a user's NUMBA_CACHE_DIR: inside
    it; a folder a parent slosh process chose (NUMBA_CACHE_DIR equal to SLOSH_NUMBA_CACHE): the
    same base, so that a child with the same sources uses the same folder."""
    name = jc.PREFIX + jc.digest()
    assert jc.folder({}) == PKG / "__pycache__" / name
    user = {"NUMBA_CACHE_DIR": str(tmp_path / "user")}
    assert jc.folder(user) == tmp_path / "user" / name
    env = dict(user)
    chosen = jc.configure(env)
    assert chosen == tmp_path / "user" / name and chosen.is_dir()
    assert env["NUMBA_CACHE_DIR"] == env[jc.MARK] == str(chosen)
    assert jc.folder(env) == chosen  # a child: the same folder, not one nested inside it


def test_folders_of_other_digests_unused_for_a_week_are_removed(tmp_path):
    old, recent = tmp_path / (jc.PREFIX + "0" * 16), tmp_path / (jc.PREFIX + "1" * 16)
    other = tmp_path / "not-ours"
    for p in (old, recent, other):
        p.mkdir()
    week = time.time() - (jc.KEEP_DAYS + 1) * 86400.0
    os.utime(old, (week, week))
    os.utime(other, (week, week))
    jc.configure({"NUMBA_CACHE_DIR": str(tmp_path)})
    assert not old.exists() and recent.exists() and other.exists()


def test_a_process_defines_its_kernels_with_the_named_folder(tmp_path):
    """In a fresh process the kernels' cache is the named folder: NUMBA_CACHE_DIR, numba's
    configuration and the step loop's cache path all point there."""
    code = (
        "import os, numba\n"
        "from slosh_cli.kernels import compiled\n"
        "print(os.environ['NUMBA_CACHE_DIR']); print(numba.config.CACHE_DIR)\n"
        "print(compiled.march_steps._cache._cache_path)\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", jc.MARK)}
    env["NUMBA_CACHE_DIR"] = str(tmp_path)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env).stdout.split()  # fmt: skip
    want = str(tmp_path / (jc.PREFIX + jc.digest()))
    assert out[0] == out[1] == want
    assert out[2].startswith(want + os.sep)
