"""The disk cache of loaded mesh files (shaderplay.meshcache): a process that draws a mesh file
loaded before reads it back with numpy and does not import trimesh (over a second on a 2-core
machine).

What a user relies on: the same pixels as a load through trimesh; an edit of the file (even one
that keeps its size and time stamp) or of an OBJ's material library is seen at once; a broken or
unwritable cache never breaks a render; a file that fails to load keeps its message."""

from __future__ import annotations

import logging
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from shaderplay import diskcache, meshcache, meshes
from shaderplay.errors import MeshError

ROOT = Path(__file__).resolve().parents[1]
SPOT = ROOT / "assets" / "meshes" / "spot.obj"

#: a unit quad of two triangles with UVs, and the same without
QUAD_UV = """v -1 -1 0
v 1 -1 0
v 1 1 0
v -1 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
f 1/1 2/2 3/3
f 1/1 3/3 4/4
"""
#: the cache's entries
ENTRIES = f"*{meshcache.SUFFIX}"
TETRA = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A private, empty cache folder (XDG_CACHE_HOME) for this test."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.delenv(meshcache.LIMIT_ENV, raising=False)
    return tmp_path / "xdg" / "shaderplay" / "meshes"


def _same(a: meshes.Mesh, b: meshes.Mesh) -> bool:
    return (np.array_equal(a.positions, b.positions) and np.array_equal(a.normals, b.normals)
            and np.array_equal(a.faces, b.faces) and a.has_uvs == b.has_uvs
            and (not a.has_uvs or np.array_equal(a.uvs, b.uvs)))


def _uncached(path: Path, monkeypatch) -> meshes.Mesh:
    with monkeypatch.context() as m:
        m.setenv(meshcache.LIMIT_ENV, "0")
        return meshes.load_mesh(path)


@pytest.mark.parametrize("text", [QUAD_UV, TETRA], ids=["with-uvs", "without-uvs"])
def test_a_cached_mesh_is_the_mesh_trimesh_loads(cache, tmp_path, monkeypatch, text):
    path = tmp_path / "m.obj"
    path.write_text(text)
    first = meshes.load_mesh(path)
    assert len(list(cache.glob(ENTRIES))) == 1
    again = meshes.load_mesh(path)
    assert _same(first, again) and _same(first, _uncached(path, monkeypatch))
    assert (again.name, again.source, again.has_uvs) == ("m", str(path), text == QUAD_UV)


def test_a_second_process_draws_the_same_pixels_without_importing_trimesh(cache, tmp_path):
    """Two ``shaderplay render --mesh FILE`` processes: the second reads the cache."""
    mesh = tmp_path / "cow.obj"
    shutil.copy(SPOT, mesh)
    outs = []
    for i in range(2):
        out = tmp_path / f"{i}.png"
        r = subprocess.run([sys.executable, "-X", "importtime", "-m", "shaderplay.cli", "render",
                            "brick", "--mesh", str(mesh), "--size", "48x48", "--msaa", "0",
                            "--out", str(out)], capture_output=True, text=True,
                           env={**os.environ, "XDG_CACHE_HOME": str(tmp_path / "xdg")})
        assert r.returncode == 0, r.stderr
        imported_trimesh = any(ln.rstrip().endswith("| trimesh") for ln in r.stderr.splitlines())
        assert imported_trimesh == (i == 0)
        outs.append(out.read_bytes())
    from PIL import Image
    a, b = (np.asarray(Image.open(tmp_path / f"{i}.png")) for i in range(2))
    assert np.array_equal(a, b) and a.std() > 0


def test_an_edit_that_keeps_size_and_time_stamp_is_loaded(cache, tmp_path):
    path = tmp_path / "m.obj"
    path.write_text(TETRA)
    st = path.stat()
    before = meshes.load_mesh(path)
    path.write_text(TETRA.replace("v 0 0 1", "v 0 0 2"))  # same length
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert path.stat().st_size == st.st_size
    after = meshes.load_mesh(path)
    assert not np.array_equal(before.positions, after.positions)
    assert after.positions[:, 2].max() == pytest.approx(1.0)  # normalised: z spans [-1, 1]
    assert len(list(cache.glob(ENTRIES))) == 2


def test_files_that_name_other_files_are_not_cached(cache, tmp_path, monkeypatch):
    """An OBJ with a material library (its texture images can reorder the UVs when trimesh
    merges materials) and a PLY naming a texture file always load through trimesh."""
    obj = tmp_path / "m.obj"
    obj.write_text("mtllib m.mtl\n" + QUAD_UV)
    (tmp_path / "m.mtl").write_text("newmtl a\nKd 1 0 0\n")
    assert meshcache.key_for(obj, obj.read_bytes()) is None
    m = meshes.load_mesh(obj)
    assert m.face_count == 2 and not list(cache.glob(ENTRIES))
    ply = tmp_path / "m.ply"
    data = b"ply\nformat ascii 1.0\ncomment TextureFile t.png\nelement vertex 0\nend_header\n"
    assert meshcache.key_for(ply, data) is None
    monkeypatch.setenv(meshcache.LIMIT_ENV, "0.0001")  # a file larger than the cache: not read
    big = tmp_path / "big.obj"
    big.write_text(TETRA * 20)
    assert not meshcache.cacheable(big, big.stat().st_size)


def test_a_save_during_the_load_is_not_filed_under_the_old_key(cache, tmp_path, monkeypatch):
    """The mesh is parsed from the bytes its key was made of: a save that lands between the
    read and trimesh's parse (over a second on a cold start) cannot put B under A's key."""
    path = tmp_path / "m.obj"
    path.write_text(TETRA)
    real_key_for = meshcache.key_for

    def key_then_save_over(p, data):
        key = real_key_for(p, data)
        p.write_text(TETRA.replace("v 0 0 1", "v 0 0 9"))  # the editor saves meanwhile
        return key

    monkeypatch.setattr(meshcache, "key_for", key_then_save_over)
    first = meshes.load_mesh(path)
    monkeypatch.setattr(meshcache, "key_for", real_key_for)
    path.write_text(TETRA)  # back to A (undo, git checkout): A's mesh, from the cache
    again = meshes.load_mesh(path)
    assert _same(first, again) and _same(again, _uncached(path, monkeypatch))


def test_parsing_the_bytes_gives_what_parsing_the_file_gives(tmp_path, monkeypatch):
    for src in (SPOT, ):
        monkeypatch.setenv(meshcache.LIMIT_ENV, "0")
        by_path = meshes.load_mesh(src)
        monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
        monkeypatch.delenv(meshcache.LIMIT_ENV)
        by_bytes = meshes.load_mesh(src)  # a miss: trimesh parses the bytes read
        assert _same(by_path, by_bytes) and by_bytes.has_uvs


def test_the_loader_and_the_format_are_part_of_the_key(cache, tmp_path, monkeypatch):
    path = tmp_path / "m.obj"
    data = TETRA.encode()
    key = meshcache.key_for(path, data)
    monkeypatch.setattr(meshcache, "_loader_digest", "another loader")
    assert meshcache.key_for(path, data) != key
    for suffix in (".gltf", ".glb"):  # their buffers/images may be other files: never cached
        assert meshcache.key_for(tmp_path / f"m{suffix}", data) is None
    # the libraries that parse: trimesh, numpy, Pillow (a Pillow-less trimesh drops UVs)
    assert all(n in diskcache.library(n, d) for n, d in (("trimesh", "trimesh"),
                                                          ("numpy", "numpy"), ("PIL", "pillow")))
    assert "dist-info" in diskcache.library("trimesh", "trimesh")


def test_a_corrupt_entry_is_loaded_again_and_rewritten(cache, tmp_path, monkeypatch):
    path = tmp_path / "m.obj"
    path.write_text(QUAD_UV)
    meshes.load_mesh(path)
    (entry,) = cache.glob(ENTRIES)
    good = entry.read_bytes()
    head = meshcache._HEAD
    magic, n, nf, flags, radius, *box = head.unpack_from(good)
    body = good[head.size + diskcache.DIGEST_SIZE:]
    flipped = bytearray(good)
    flipped[-1] ^= 1  # one bit of the last UV
    # a header that does not fit its arrays, though its digest is right
    h = head.pack(magic, n + 1, nf, flags, radius, *box)
    miscounted = diskcache.pack_entry(h, body)
    # another radius (the camera's framing, u_mesh_radius): the digest covers the header too
    h = head.pack(magic, n, nf, flags, 0.01, *box)
    wrong_radius = h + good[head.size:]
    for bad in (b"", b"not a mesh", good[: len(good) // 2], bytes(flipped), miscounted,
                wrong_radius, good.replace(b"SPMESH2", b"SPMESH9", 1)):
        entry.write_bytes(bad)
        m = meshes.load_mesh(path)
        assert _same(m, _uncached(path, monkeypatch))
        assert entry.read_bytes() == good  # written again


def test_an_unwritable_cache_only_warns(tmp_path, monkeypatch, caplog):
    blocker = tmp_path / "xdg"
    blocker.write_text("a file where the cache folder would go")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))
    monkeypatch.setattr(meshcache, "_warned_unwritable", False)
    path = tmp_path / "m.obj"
    path.write_text(TETRA)
    with caplog.at_level(logging.WARNING, logger="shaderplay"):
        for _ in range(3):
            assert meshes.load_mesh(path).face_count == 4
    warnings = [r for r in caplog.records if "mesh cache" in r.getMessage()]
    assert len(warnings) == 1 and "not written" in warnings[0].getMessage()


def test_off_and_the_size_limit(cache, tmp_path, monkeypatch):
    path = tmp_path / "m.obj"
    path.write_text(TETRA)
    monkeypatch.setenv(meshcache.LIMIT_ENV, "0")
    meshes.load_mesh(path)
    assert not cache.exists() or not list(cache.glob(ENTRIES))
    # a limit of two and a half entries: the least recently used ones go
    monkeypatch.delenv(meshcache.LIMIT_ENV)
    meshes.load_mesh(path)
    (entry,) = cache.glob(ENTRIES)
    limit_mb = 2.5 * entry.stat().st_size / 2**20
    monkeypatch.setenv(meshcache.LIMIT_ENV, repr(limit_mb))
    for i in range(4):
        p = tmp_path / f"t{i}.obj"
        p.write_text(TETRA.replace("v 1 0 0", f"v {i + 1} 0 0"))
        meshes.load_mesh(p)
    left = sorted(cache.glob(ENTRIES), key=lambda e: e.stat().st_mtime_ns)
    assert len(left) == 2 and sum(e.stat().st_size for e in left) <= limit_mb * 2**20
    newest = meshcache._entry(meshcache.key_for(p, p.read_bytes()))
    assert newest in left


def test_a_file_that_fails_to_load_is_not_cached(cache, tmp_path):
    path = tmp_path / "broken.obj"
    path.write_text("v 0 0 0\nv 1 0 0\n")  # points, no faces
    messages = []
    for _ in range(2):
        with pytest.raises(MeshError) as e:
            meshes.load_mesh(path)
        messages.append(str(e.value))
    assert messages[0] == messages[1] and "broken.obj" in messages[0]
    assert not cache.exists() or not list(cache.glob(ENTRIES))


@pytest.mark.parametrize("name", sorted(meshes.BUILTIN_MESHES))
def test_a_built_in_mesh_read_back_is_the_mesh_made(cache, monkeypatch, name):
    """Built-in meshes are cached too (a render of one then imports no numpy): read back, the
    same arrays, radius and bounds as made; the cache off, nothing is written."""
    made = meshes.get_mesh(name)
    assert len(list(cache.glob(ENTRIES))) == 1
    again = meshes.get_mesh(name)
    assert type(again.__dict__["_positions"]).__name__ == "_Packed"  # bytes until read
    assert (again.vertex_count, again.face_count, again.has_uvs) == \
        (made.vertex_count, made.face_count, made.has_uvs)
    assert again.radius() == made.radius() and again.bounds() == made.bounds()
    assert again.raw("positions") == made.positions.tobytes()
    assert _same(made, again) and (again.name, again.source) == (name, "built-in")
    fresh = meshes.BUILTIN_MESHES[name]()
    assert _same(fresh, again)
    monkeypatch.setenv(meshcache.LIMIT_ENV, "0")
    for e in cache.glob(ENTRIES):
        e.unlink()
    assert _same(meshes.get_mesh(name), made) and not list(cache.glob(ENTRIES))


def test_the_entry_radius_and_bounds_are_not_used_for_other_positions(cache):
    """A mesh read back from the cache brings its radius and bounds; once its positions are
    replaced (dataclasses.replace) or read (and so maybe changed in place), they are computed
    from the positions, and the camera fits the mesh as it is."""
    import dataclasses

    from shaderplay.scene import Camera

    class Fx:
        default_camera = (30.0, 20.0, 3.2)

    meshes.get_mesh("sphere")
    m = meshes.get_mesh("sphere")
    assert m.packed and m.radius() == pytest.approx(1.0)
    big = dataclasses.replace(m, positions=m.positions * 3)
    assert big.radius() == pytest.approx(3.0) and big.bounds()[1][1] == pytest.approx(3.0)
    assert Camera.of(Fx(), big).distance == pytest.approx(Camera().fit_distance(big.positions))
    t = meshes.get_mesh("torus")
    t = meshes.get_mesh("torus")
    t.positions *= 3  # in place: the mesh no longer holds the cache's bytes
    assert not t.packed
    assert Camera.of(Fx(), t).distance == pytest.approx(Camera().fit_distance(t.positions))
    assert Camera.of(Fx(), t).distance > 9


def test_entries_of_the_old_format_are_pruned_too(cache, tmp_path, monkeypatch):
    cache.mkdir(parents=True)
    old = cache / ("0" * 40 + ".npz")  # FORMAT 1 wrote numpy .npz files
    old.write_bytes(b"x" * 4096)
    os.utime(old, (1, 1))  # the least recently used
    path = tmp_path / "m.obj"
    path.write_text(TETRA)
    monkeypatch.setenv(meshcache.LIMIT_ENV, repr(1024 / 2**20))
    meshes.load_mesh(path)
    assert not old.exists() and len(list(cache.glob(ENTRIES))) == 1
