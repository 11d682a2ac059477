"""The Python module against the command line: the same film for the same scene, settings and
steps; settings refused as the flags are; checkpoints; images with the film in them."""
import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import bubble

SCENES = os.environ["BUBBLE_SCENES_DIR"]
EXECUTABLE = os.environ["BUBBLE_EXECUTABLE"]
BUBBLE = os.path.join(SCENES, "bubble.gltf")
SETTINGS = {"resolution": 16, "air_flow": 0.05, "seed": 3}


def simulated(tmp_path, steps, *flags):
    """`bubble simulate`'s cells (--dump-cells) and stats."""
    cells, stats = tmp_path / "cells.csv", tmp_path / "stats.json"
    subprocess.run([EXECUTABLE, "simulate", BUBBLE, "--steps", str(steps), "--dump-cells", str(cells), "--stats", str(stats), *flags],
                   check=True, stdout=subprocess.DEVNULL)
    with open(cells, newline="") as f:
        return list(csv.DictReader(f)), json.loads(stats.read_text())


def test_state_equals_simulate_dump_cells(tmp_path):
    s = bubble.Simulation(BUBBLE, **SETTINGS)
    s.step(12)
    thickness = s.thickness_nm()
    n = s.resolution
    assert thickness.shape == (s.patches, n, n) and thickness.dtype == np.float32
    rows, cli_stats = simulated(tmp_path, 12, "--resolution", "16", "--air-flow", "0.05", "--seed", "3")
    assert len(rows) == thickness.size
    patch, i, j = (np.array([int(r[k]) for r in rows]) for k in ("patch", "i", "j"))
    # %.9g keeps every bit of a float
    np.testing.assert_array_equal(thickness[patch, j, i], np.array([float(r["thickness_nm"]) for r in rows], dtype=np.float32))
    np.testing.assert_array_equal(s.surfactant()[patch, j, i], np.array([float(r["surfactant"]) for r in rows], dtype=np.float32))
    velocity = s.velocity_world()
    assert velocity.shape == (s.patches, n, n, 3)
    np.testing.assert_allclose(velocity[patch, j, i], np.array([[float(r[k]) for k in ("ux", "uy", "uz")] for r in rows]),
                               rtol=1e-8, atol=1e-15)
    np.testing.assert_allclose(s.cell_positions()[patch, j, i], np.array([[float(r[k]) for k in "xyz"] for r in rows]), rtol=1e-8)
    stats = s.stats()
    assert stats["steps"] == 12 and stats["resolution"] == 16 and stats["physics"]["air_flow"] == 0.05
    for key in ("volume_start", "volume_end", "surfactant_end", "kinetic_energy", "thickness_mean_nm", "enstrophy", "physics"):
        assert stats[key] == cli_stats[key], key


def test_bad_keywords():
    with pytest.raises(ValueError, match=r"air_flow: 5 is outside \[0, 2\] m/s"):
        bubble.Simulation(BUBBLE, air_flow=5)
    with pytest.raises(ValueError, match="resolution: 17 is not even"):
        bubble.Simulation(BUBBLE, resolution=17)
    with pytest.raises(ValueError, match="model: 'wet' is not chemomechanical or stam"):
        bubble.Simulation(BUBBLE, model="wet")
    with pytest.raises(TypeError, match="unexpected keyword argument 'air_flowz'"):
        bubble.Simulation(BUBBLE, air_flowz=0.1)
    with pytest.raises(TypeError, match="air_flow must be a number"):
        bubble.Simulation(BUBBLE, air_flow="fast")
    with pytest.raises(ValueError, match="burst_time: needs burst_at"):
        bubble.Simulation(BUBBLE, resolution=16, burst_time=1.0)
    with pytest.raises(ValueError, match="missing.gltf"):
        bubble.Simulation(os.path.join(SCENES, "missing.gltf"))
    for wrong, message in ((dict(model=1), "model must be a string"), (dict(burst_at="0,0,0"), "burst_at must be a sequence"),
                           (dict(device=1.5), "device must be")):
        with pytest.raises(TypeError, match=message):
            bubble.Simulation(BUBBLE, resolution=16, **wrong)
    assert bubble.SETTINGS["air_flow"] == (0.0, 2.0, "m/s")


def test_state_round_trip(tmp_path):
    path = str(tmp_path / "film.bubblestate")
    a = bubble.Simulation(BUBBLE, **SETTINGS)
    a.step(5)
    a.save_state(path)
    a.step(5)
    b = bubble.Simulation(BUBBLE, **SETTINGS)
    b.load_state(path)
    assert b.steps == 5
    b.step(5)
    np.testing.assert_array_equal(a.thickness_nm(), b.thickness_nm())
    other = bubble.Simulation(BUBBLE, resolution=16, air_flow=0.05, seed=4)
    with pytest.raises(ValueError):
        other.load_state(path)


def test_render_to_array_and_file(tmp_path):
    s = bubble.Simulation(BUBBLE, resolution=16)
    s.step(2)
    image = s.render(width=64, height=48)
    assert image.shape == (48, 64, 4) and image.dtype == np.float32
    assert np.isfinite(image).all()
    # the film covers the middle and is coloured, the sky shows at the corners
    assert image[24, 32, 3] > 0.0 and image[24, 32, :3].max() > 0.0
    assert not np.array_equal(image[24, 32], image[0, 0])
    assert (image[..., 3] == 1.0).all()  # over the sky
    alone = s.render(width=64, height=48, background="none")  # the film alone: alpha its coverage
    assert alone[0, 0, 3] == 0.0 and 0.0 < alone[24, 32, 3] < 1.0
    assert (s.render(width=64, height=48)[..., 3] == 1.0).all()  # the sky is back for the next call
    with pytest.raises(ValueError, match="background: 'black' is not sky or none"):
        s.render(width=8, height=8, background="black")
    path = tmp_path / "frame.png"
    s.render(str(path), width=64, height=48)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    glb = tmp_path / "film.glb"
    s.export_gltf(str(glb), tessellation=4)
    assert glb.read_bytes()[:4] == b"glTF"


def test_step_releases_the_gil():
    s = bubble.Simulation(BUBBLE, resolution=16)
    s.step(1)  # pipelines built
    done = threading.Event()
    took = []

    def run():
        start = time.perf_counter()
        s.step(20)
        took.append(time.perf_counter() - start)
        done.set()

    worker = threading.Thread(target=run)
    last, longest = time.perf_counter(), 0.0
    worker.start()
    while not done.is_set():  # this thread keeps running while the other steps
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
    worker.join()
    assert longest < 0.5 * took[0], (longest, took[0])


def test_outputs_never_overwrite_the_scene_and_paths_hold_no_nul(tmp_path):
    scene = tmp_path / "scene.gltf"
    scene.write_bytes(open(BUBBLE, "rb").read())
    s = bubble.Simulation(str(scene), resolution=16)
    for write in (s.save_state, s.render, s.export_gltf):
        with pytest.raises(ValueError, match="is the simulation's scene"):
            write(str(scene))
    assert scene.read_bytes() == open(BUBBLE, "rb").read()
    with pytest.raises(ValueError, match="NUL"):
        s.render(str(tmp_path / "a.txt") + "\0.png")
    with pytest.raises(ValueError, match="NUL"):
        bubble.Simulation(BUBBLE + "\0junk", resolution=16)
    with pytest.raises(ValueError, match=r"step: 1000000000 steps is outside \[0, 1e8\]"):
        s.step(10**9)
    with pytest.raises(ValueError, match="max_memory_gb"):
        bubble.Simulation(BUBBLE, resolution=16, max_memory_gb=0)
    with pytest.raises(ValueError, match="max_memory_gb"):
        bubble.Simulation(BUBBLE, resolution=512, max_memory_gb=0.5)


def test_ctrl_c_interrupts_a_long_step():
    script = ("import bubble, sys\n"
              f"s = bubble.Simulation({BUBBLE!r}, resolution=16)\n"
              "print('ready', flush=True)\n"
              "try:\n    s.step(10**8)\nexcept KeyboardInterrupt:\n    print('interrupted', s.steps, flush=True)\n")
    run = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, env=os.environ)
    assert run.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    run.send_signal(signal.SIGINT)
    out, _ = run.communicate(timeout=30)
    assert out.startswith("interrupted"), out
    assert int(out.split()[1]) > 0


def test_films_are_patch_ranges_of_the_arrays():
    s = bubble.Simulation(os.path.join(SCENES, "bubbles.gltf"), resolution=16)
    films = s.films()
    assert [(f["node"], f["name"]) for f in films] == [(0, "large"), (1, "medium"), (2, "small")]
    assert films[0]["first_patch"] == 0 and films[-1]["patch_end"] == s.thickness_nm().shape[0]
    assert all(a["patch_end"] == b["first_patch"] for a, b in zip(films, films[1:]))
    s.step(2)
    h = s.thickness_nm()
    small = h[films[2]["first_patch"]:films[2]["patch_end"]]
    assert abs(float(small.max()) - s.stats()["films"][2]["thickness_max_nm"]) < 1e-3


def test_an_animated_scene_plays_and_its_film_thins_as_it_stretches(tmp_path):
    scene = tmp_path / "stretch.gltf"
    maker = os.path.join(os.path.dirname(__file__), "..", "cli", "make_animated_gltf.py")
    subprocess.run([sys.executable, maker, SCENES, str(scene)], check=True)
    s = bubble.Simulation(str(scene), resolution=16, cpu=True)
    start = s.stats()
    assert start["animation"] == "stretch"
    s.step(60)  # one second: the stretch's peak, twice the height
    end = s.stats()
    assert end["surface_area_m2"] > 1.5 * start["surface_area_m2"]
    assert end["volume_end"] == pytest.approx(start["volume_end"], rel=1e-6)
    assert end["thickness_mean_nm"] == pytest.approx(start["thickness_mean_nm"] * start["surface_area_m2"] / end["surface_area_m2"], rel=1e-3)
    still = bubble.Simulation(str(scene), resolution=16, cpu=True, animation="none")
    still.step(60)
    assert still.stats()["animation"] is None
    assert still.stats()["surface_area_m2"] == pytest.approx(start["surface_area_m2"])
    with pytest.raises(ValueError, match="no animation 'wobble'"):
        bubble.Simulation(str(scene), resolution=16, cpu=True, animation="wobble")
    with pytest.raises(TypeError, match="animation must be"):
        bubble.Simulation(str(scene), resolution=16, cpu=True, animation=2.5)


def test_a_poked_shape_moves_and_a_poke_needs_shape_dynamics():
    s = bubble.Simulation(BUBBLE, resolution=16, cpu=True, shape_dynamics=True, poke=(0, 1, 0, 0.5))
    s.step(4)
    stats = s.stats()
    assert stats["shape_height_min_m"] < stats["shape_height_max_m"]
    with pytest.raises(ValueError, match="needs --shape-dynamics on|shape_dynamics"):
        bubble.Simulation(BUBBLE, resolution=16, cpu=True, poke=(0, 1, 0, 0.5))
    with pytest.raises(ValueError, match="poke"):
        bubble.Simulation(BUBBLE, resolution=16, cpu=True, shape_dynamics=True, poke=(0, 1, 0, 50))
    with pytest.raises(TypeError, match="poke must be"):
        bubble.Simulation(BUBBLE, resolution=16, cpu=True, shape_dynamics=True, poke="here")
