"""Numba's cache keyed by the kernels' sources (biped.numba_cache)."""

import ast
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numba

import biped
from biped import numba_cache

PACKAGE = Path(biped.__file__).resolve().parent


def _copy_package(tmp_path: Path) -> Path:
    target = tmp_path / "biped"
    shutil.copytree(PACKAGE, target, ignore=shutil.ignore_patterns("__pycache__"))
    return target


def test_the_digest_changes_with_a_kernels_source_and_not_with_a_report(tmp_path):
    copy = _copy_package(tmp_path)
    before = numba_cache.source_digest(copy)
    assert before == numba_cache.source_digest(PACKAGE)  # wherever the package lies
    report = copy / "experiments" / "report.py"
    report.write_text(report.read_text() + "\n# an edit of a report\n")
    assert numba_cache.source_digest(copy) == before
    # terrain.py's contact geometry is inlined into batch_kernel's compiled code.
    terrain = copy / "dynamics" / "terrain.py"
    terrain.write_text(terrain.read_text() + "\n# an edit of the contact\n")
    assert numba_cache.source_digest(copy) != before


def test_no_module_with_kernels_imports_what_the_digest_leaves_out():
    # A kernel reads (and freezes) only constants of modules imported at module level.
    unkeyed = tuple(f"biped.{name}" for name in numba_cache.UNKEYED_SUBPACKAGES)
    for path in numba_cache.kernel_sources():
        tree = ast.parse(path.read_text())
        for node in tree.body:
            if isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            elif isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            else:
                continue
            assert not any(n == u or n.startswith(u + ".") for n in names for u in unkeyed), path


def test_importing_biped_points_numbas_cache_at_the_digests_directory():
    from biped.dynamics import step_kernel

    directory = Path(numba.config.CACHE_DIR)
    assert directory.name == numba_cache.CACHE_PREFIX + numba_cache.source_digest()
    assert os.environ["NUMBA_CACHE_DIR"] == str(directory)
    # A kernel compiled with cache=True stores its machine code there.
    cache_path = Path(step_kernel.physics_kernel_at._cache._cache_path)
    assert directory in cache_path.parents


def test_a_worker_inherits_its_parents_directory_and_a_users_base_is_kept(monkeypatch, tmp_path):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "mine"))
    assert numba_cache.cache_base() == tmp_path / "mine"
    ours = tmp_path / "mine" / (numba_cache.CACHE_PREFIX + "0123456789abcdef")
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(ours))
    assert numba_cache.cache_base() == tmp_path / "mine"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert numba_cache.cache_base() == tmp_path / "xdg" / "biped" / "numba"


def test_an_edit_of_an_inlined_kernels_constant_is_compiled_again(tmp_path):
    # Numba alone (0.6x) reloads a's cached machine code after b.py changes (a's file did
    # not), and returns 2.0 both times; keyed by the digest, the second run returns 3.0.
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "__init__.py").write_text(
        "from pathlib import Path\n"
        "from biped import numba_cache\n"
        "numba_cache.configure(Path(__file__).parent)\n"
    )
    b = package / "b.py"
    b.write_text(
        textwrap.dedent(
            """
            import numba
            K = 1.0
            @numba.njit(cache=True, inline="always")
            def g(x):
                return x + K
            """
        )
    )
    (package / "a.py").write_text(
        textwrap.dedent(
            """
            import numba
            from pkg.b import g
            @numba.njit(cache=True)
            def f(x):
                return g(x)
            """
        )
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), str(PACKAGE.parent)])

    def run() -> float:
        out = subprocess.run(
            [sys.executable, "-c", "from pkg.a import f; print(f(1.0))"],
            env=env, cwd=tmp_path, capture_output=True, text=True, check=True,
        )  # fmt: skip
        return float(out.stdout)

    assert run() == 2.0
    assert run() == 2.0  # from the cache
    b.write_text(b.read_text().replace("K = 1.0", "K = 2.0"))
    assert run() == 3.0
    assert len(list((tmp_path / "cache").glob(numba_cache.CACHE_PREFIX + "*"))) == 2
