"""The Python module against the C++ library and the command line (run by ctest:
PYTHONPATH=build/python, VISCACHE_CLI and VISCACHE_CPP_FIGURES set by tests/CMakeLists.txt)."""

import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import viscache

CLI = os.environ.get("VISCACHE_CLI")
FIGURES = os.environ.get("VISCACHE_CPP_FIGURES")
SMALL = (48, 32)


def test_render_gives_a_float_image_of_the_asked_shape():
    img = viscache.render(spp=4, resolution=SMALL)
    assert img.shape == (32, 48, 3)
    assert img.dtype == np.float32
    assert np.isfinite(img).all()
    assert img.mean() > 0.01  # the Cornell box is lit


def test_same_seed_same_image_other_seed_other_image():
    a = viscache.render(spp=4, resolution=SMALL, seed=3)
    b = viscache.render(spp=4, resolution=SMALL, seed=3)
    c = viscache.render(spp=4, resolution=SMALL, seed=4)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


@pytest.mark.skipif(not CLI, reason="VISCACHE_CLI names the viscache program (set by ctest)")
def test_image_is_the_command_lines_bit_for_bit(tmp_path):
    img = viscache.render(spp=8, resolution=(64, 48), seed=5)
    viscache.write_image(str(tmp_path / "python.exr"), img)
    subprocess.run([CLI, "render", "--res", "64x48", "--spp", "8", "--seed", "5", "--quiet",
                    "--out", str(tmp_path / "cli.exr")], check=True)
    diff = subprocess.run([CLI, "diff", str(tmp_path / "python.exr"), str(tmp_path / "cli.exr")],
                          check=True, capture_output=True, text=True).stdout
    assert diff.splitlines()[0].split() == ["relMSE", "0"], diff


def test_automatic_split_renders_the_same_image_within_noise():
    # split="auto" picks its count as it renders: the image is the unsplit one's, up to noise
    # (the mean of two 64-spp Cornell boxes agrees within a few percent).
    fixed = viscache.render(spp=64, resolution=(32, 32), seed=5, split=1)
    auto = viscache.render(spp=64, resolution=(32, 32), seed=6, split="auto")
    assert auto.shape == fixed.shape
    assert abs(auto.mean() / fixed.mean() - 1) < 0.05


def test_split_is_the_command_lines_split(tmp_path):
    # The default path does not split; split=3 must reach the renderer as --split 3 does.
    img = viscache.render(spp=4, resolution=(64, 48), seed=2, split=3)
    assert not np.array_equal(img, viscache.render(spp=4, resolution=(64, 48), seed=2))
    viscache.write_image(str(tmp_path / "python.exr"), img)
    subprocess.run([CLI, "render", "--res", "64x48", "--spp", "4", "--seed", "2", "--split", "3",
                    "--quiet", "--out", str(tmp_path / "cli.exr")], check=True)
    diff = subprocess.run([CLI, "diff", str(tmp_path / "python.exr"), str(tmp_path / "cli.exr")],
                          check=True, capture_output=True, text=True).stdout
    assert diff.splitlines()[0].split() == ["relMSE", "0"], diff


def test_progress_is_reported_after_every_pass():
    seen = []
    viscache.render(spp=5, resolution=SMALL, progress=lambda done, total, s: seen.append(done))
    assert seen == [1, 2, 3, 4, 5]


def test_cache_path_and_ir_render_the_same_scene_as_path():
    scene = viscache.cornell_box(resolution=SMALL)
    cache = viscache.Cache.build(scene, records=300, map_resolution=64)
    assert cache.records == 300 and cache.bytes > 0
    reference = viscache.render(scene, spp=64).mean()
    for integrator in ["cache-path", "ir"]:
        img = viscache.render(scene, integrator=integrator, spp=16, cache=cache)
        assert img.shape == (32, 48, 3)
        assert abs(img.mean() / reference - 1) < 0.15, integrator


def test_cached_visibility_agrees_with_exact_rays():
    scene = viscache.cornell_box(resolution=(64, 64))
    cache = viscache.Cache.build(scene, records=300, map_resolution=64)
    points, normals = viscache.camera_path_points(scene, 4000, seed=2)
    half = len(points) // 2
    a, b, an, bn = points[:half], points[half:2 * half], normals[:half], normals[half:2 * half]
    cached = viscache.visibility(cache, a, b, an, bn)
    exact = viscache.exact_visibility(scene, a, b, an, bn)
    assert cached.shape == exact.shape == (half,)
    agree = ((cached < 0) | (cached >= 0.5)) == (exact > 0.5)
    assert agree.mean() > 0.9
    # Some pairs are blocked and some are not: the test can tell the two apart.
    assert 0.05 < exact.mean() < 0.95


@pytest.mark.skipif(not FIGURES, reason="VISCACHE_CPP_FIGURES: the C++ example's output (ctest)")
def test_visibility_is_the_cpp_librarys():
    table = np.loadtxt(os.path.join(FIGURES, "visibility.txt"), dtype=np.float64)
    assert table.shape[1] == 14 and len(table) > 100
    scene = viscache.cornell_box(resolution=(64, 64))
    cache = viscache.Cache.load(os.path.join(FIGURES, "cache.vcache"), scene)
    a, b, an, bn = (table[:, 3 * k:3 * k + 3] for k in range(4))  # float64: converted once
    np.testing.assert_allclose(viscache.visibility(cache, a, b, an, bn), table[:, 12], atol=1e-6)
    np.testing.assert_array_equal(viscache.exact_visibility(scene, a, b, an, bn), table[:, 13])


def test_cache_saves_and_loads(tmp_path):
    scene = viscache.cornell_box(resolution=SMALL)
    cache = viscache.Cache.build(scene, records=200, map_resolution=32, seed=4)
    cache.refine(10)
    path = str(tmp_path / "c.vcache")
    cache.save(path)
    loaded = viscache.Cache.load(path, scene)
    points, normals = viscache.camera_path_points(scene, 1000, seed=1)
    a, b = points[:500], points[500:1000]
    np.testing.assert_array_equal(viscache.visibility(cache, a, b),
                                  viscache.visibility(loaded, a, b))


def test_bad_input_raises_with_the_file_and_line(tmp_path):
    bad = tmp_path / "bad.pbrt"
    bad.write_text('WorldBegin\nFrobnicate "x"\nWorldEnd\n')
    with pytest.raises(RuntimeError, match=r"bad\.pbrt:2"):
        viscache.load_scene(str(bad))
    with pytest.raises(RuntimeError, match="absent.pbrt"):
        viscache.load_scene(str(tmp_path / "absent.pbrt"))
    with pytest.raises(RuntimeError, match="integrator"):
        viscache.render(integrator="bidir", spp=1, resolution=SMALL)
    with pytest.raises(RuntimeError, match="image size"):
        viscache.render(spp=1, resolution=(20000, 10))
    with pytest.raises(RuntimeError, match="split"):
        viscache.render(spp=1, resolution=SMALL, split=100)
    with pytest.raises(ValueError, match="split"):
        viscache.render(spp=1, resolution=SMALL, split="many")
    with pytest.raises(RuntimeError, match="threads"):
        viscache.render(spp=1, resolution=SMALL, threads=100000)
    scene = viscache.cornell_box(resolution=SMALL)
    with pytest.raises(RuntimeError, match="not a viscache cache|cache"):
        viscache.Cache.load(str(bad), scene)
    with pytest.raises(RuntimeError, match="capacity"):
        viscache.Cache.build(scene, records=0)
    with pytest.raises(RuntimeError, match="alpha"):
        viscache.Cache.build(scene, records=10, map_resolution=16, alpha=2)
    cache = viscache.Cache.build(scene, records=50, map_resolution=16)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        viscache.visibility(cache, np.zeros((4, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="as many"):
        viscache.visibility(cache, np.zeros((4, 3)), np.zeros((5, 3)))


def test_render_releases_the_gil():
    ticks = 0
    done = threading.Event()

    def work():
        viscache.render(spp=64, resolution=(96, 96))
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    assert ticks > 10  # this thread ran while the other one rendered


def test_ctrl_c_stops_a_render_with_keyboard_interrupt():
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        viscache.render(time=60, resolution=SMALL)
    assert time.monotonic() - start < 10
