"""Videos of the arm (video/, `render-trajectory`): decoded by ffprobe/ffmpeg, looked at pixel by pixel.

A short run (`fosmc simulate`, rfismsc, two trials of 1 s) is rendered on models/two_link_arm.xml with and
without the reference ghost; the fmpy result of the FMU pair (controller + plant FMU in fmpy's container)
is rendered too. The first, middle and last frame of each video are written as PNG stills into
target/test-video-stills/ for a person to look at.

Tolerances: the end effector found in the image (the orange link's pixel farthest from the elbow's
projection) lies within 6 px of the tip site's projection. The farthest pixel is the capsule's end cap,
one capsule radius (0.03 m, 3.3 px at this camera's 110 px/m) beyond the site, and anti-aliasing and the
H.264 encoding (yuv420p halves the colour resolution) blur the edge by up to 2 px more: 3.3 + 2, rounded up.
"""

from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path

import mujoco
import numpy as np
import pytest
from PIL import Image

from conftest import REPO, fmpy_container

RENDER = REPO / "target" / "release" / "render-trajectory"
FOSMC = REPO / "target" / "release" / "fosmc"
MJCF = REPO / "models" / "two_link_arm.xml"
STILLS = REPO / "target" / "test-video-stills"
FPS = 30
WIDTH, HEIGHT = 640, 480
TRIAL_LENGTH = 1.0
TIP_TOLERANCE_PX = 6.0


def run(*args) -> subprocess.CompletedProcess:
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, check=True)


@pytest.fixture(scope="module")
def videos(tmp_path_factory) -> dict[str, Path]:
    """Both binaries built, one short run simulated, and rendered with and without the reference."""
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "fosmc-video", "-p", "fosmc-report"], cwd=REPO, check=True)
    out = tmp_path_factory.mktemp("video")
    csv_path = out / "rfismsc.csv"
    run(FOSMC, "simulate", "--method", "rfismsc", "--trials", 2, "--trial-length", TRIAL_LENGTH, "--out", csv_path)
    shown = run(RENDER, "--mjcf", MJCF, "--csv", csv_path, "--out", out)
    run(RENDER, "--mjcf", MJCF, "--csv", csv_path, "--out", out, "--name", "bare", "--no-reference", "--no-gif")
    assert "wrote" in shown.stdout and "frame 60/60" in shown.stderr, (shown.stdout, shown.stderr)
    return {"csv": csv_path, "mp4": out / "rfismsc.mp4", "gif": out / "rfismsc.gif", "frames": out / "rfismsc.frames.csv",
            "bare": out / "bare.mp4", "bare_frames": out / "bare.frames.csv"}


def probe(path: Path) -> dict:
    r = run("ffprobe", "-v", "error", "-select_streams", "v:0", "-count_frames", "-show_entries",
            "stream=codec_name,width,height,pix_fmt,nb_read_frames,r_frame_rate:format=duration", "-of", "json", path)
    return json.loads(r.stdout)


def decode(path: Path) -> np.ndarray:
    """Every frame as (frames, height, width, 3) uint8 RGB."""
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", str(path), "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
                         capture_output=True, check=True).stdout
    return np.frombuffer(raw, dtype=np.uint8).reshape(-1, HEIGHT, WIDTH, 3)


def stills(frames: np.ndarray, name: str) -> None:
    STILLS.mkdir(parents=True, exist_ok=True)
    for label, k in (("first", 0), ("middle", len(frames) // 2), ("last", len(frames) - 1)):
        Image.fromarray(frames[k]).save(STILLS / f"{name}_{label}.png")


def frame_rows(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def project(cam: dict, p: np.ndarray) -> np.ndarray:
    """A world point to its pixel (x right, y down) through the frame's camera, as mjr_render sets up
    OpenGL: look-at from pos along forward with up; a frustum about frustum_center whose half width is
    the half height times the viewport's aspect ratio."""
    pos = np.array([float(cam[f"pos_{a}"]) for a in "xyz"])
    fwd = np.array([float(cam[f"forward_{a}"]) for a in "xyz"])
    up = np.array([float(cam[f"up_{a}"]) for a in "xyz"])
    right = np.cross(fwd, up)
    d = p - pos
    near, bottom, top = float(cam["frustum_near"]), float(cam["frustum_bottom"]), float(cam["frustum_top"])
    x, y = d @ right * near / (d @ fwd), d @ up * near / (d @ fwd)
    half_w = 0.5 * (top - bottom) * WIDTH / HEIGHT
    nx = (x - (float(cam["frustum_center"]) - half_w)) / (2 * half_w)
    ny = (y - bottom) / (top - bottom)
    return np.array([nx * WIDTH, (1 - ny) * HEIGHT])


def orange_mask(frame: np.ndarray) -> np.ndarray:
    """Pixels of link 2 (material rgba 0.85 0.45 0.15, shaded): red well above blue and above green. The
    backdrop (0.72 0.75 0.80) and link 1 (0.20 0.45 0.80) have more blue than red."""
    r, g, b = (frame[..., i].astype(int) for i in range(3))
    return (r - b > 60) & (r - g > 25)


def test_mp4_decodes_as_h264_at_the_stated_rate_and_size(videos):
    info = probe(videos["mp4"])
    s = info["streams"][0]
    # Two trials of 1 s at 30 fps: 60 frames, 2 s.
    assert (s["codec_name"], s["width"], s["height"], s["pix_fmt"], s["r_frame_rate"]) == ("h264", WIDTH, HEIGHT, "yuv420p", "30/1")
    assert int(s["nb_read_frames"]) == round(2 * TRIAL_LENGTH * FPS)
    # The container's duration is the frames' (1/30 s each): within one frame.
    assert abs(float(info["format"]["duration"]) - 2 * TRIAL_LENGTH) <= 1 / FPS
    # +faststart: the index (moov) comes before the media data (mdat), so a browser plays while loading.
    data = videos["mp4"].read_bytes()
    assert data.index(b"moov") < data.index(b"mdat")
    # The GIF preview: 10 fps, 320 px wide, the same 2 s.
    gif = Image.open(videos["gif"])
    assert gif.size == (320, 240) and gif.n_frames == round(2 * TRIAL_LENGTH * 10)
    frames = frame_rows(videos["frames"])
    assert [r["trial"] for r in frames] == ["1"] * 30 + ["2"] * 30


def test_frames_are_not_blank_and_change_as_the_arm_moves(videos):
    frames = decode(videos["mp4"])
    stills(frames, "rfismsc")
    for k in (0, len(frames) // 2, len(frames) - 1):
        # Not one colour: the backdrop, the arm and the caption (spread of pixel values, 0–255 scale).
        assert frames[k].std() > 20, k
        # The arm: saturated pixels (the links, and the green ghost over them); the backdrop and the
        # caption are grey (channels within 20 of each other).
        f = frames[k].astype(int)
        assert (f.max(axis=2) - f.min(axis=2) > 60).sum() > 300, f"frame {k}: no arm"
    # Consecutive frames differ where the arm moved: within each 1 s trial the reference (a sine) keeps
    # the arm moving, so no two neighbours are the same picture (mean |difference| over all pixels > 0.05).
    diffs = np.abs(np.diff(frames.astype(np.int16), axis=0)).mean(axis=(1, 2, 3))
    assert (diffs > 0.05).all(), diffs.round(3)


def test_reference_ghost_is_drawn(videos):
    shown, bare = decode(videos["mp4"]), decode(videos["bare"])
    assert shown.shape == bare.shape
    k = len(shown) // 2
    green = lambda f: ((f[..., 1].astype(int) - f[..., 0] > 30) & (f[..., 1].astype(int) - f[..., 2] > 10)).sum()
    # The ghost (rgba 0.20 0.80 0.30, a quarter opaque) tints a sleeve around the arm green; without it
    # there is no green at all (backdrop and links are not).
    assert green(shown[k]) > 300 and green(bare[k]) < 20, (green(shown[k]), green(bare[k]))


def tip_offsets(frames: np.ndarray, rows: list[dict], csv_path: Path, mjcf: Path) -> tuple[np.ndarray, np.ndarray]:
    """Per frame: the distance [px] from the end effector found in the image (the orange pixel farthest
    from the elbow's projection) to the projection of the `tip` site, which Python `mujoco` places from
    the CSV row the frame shows; and that projection."""
    with open(csv_path, newline="") as f:
        samples = list(csv.DictReader(f))
    model = mujoco.MjModel.from_xml_path(str(mjcf))
    data = mujoco.MjData(model)
    tip, elbow = model.site("tip").id, model.body("link2").id
    adr = [model.joint(n).qposadr[0] for n in ("shoulder", "elbow")]
    errors, projected = [], []
    for frame, row in zip(frames, rows, strict=True):
        sample = samples[int(row["row"])]
        data.qpos[adr] = [float(sample["q1"]), float(sample["q2"])]
        mujoco.mj_kinematics(model, data)
        p_tip, p_elbow = project(row, data.site_xpos[tip]), project(row, data.xpos[elbow])
        ys, xs = np.nonzero(orange_mask(frame))
        assert len(xs) > 200, f"frame {row['frame']}: link 2 not visible"
        pixels = np.stack([xs + 0.5, ys + 0.5], axis=1)
        found = pixels[np.argmax(np.linalg.norm(pixels - p_elbow, axis=1))]
        errors.append(np.linalg.norm(found - p_tip))
        projected.append(p_tip)
    return np.array(errors), np.array(projected)


def test_end_effector_pixel_follows_the_projected_tip(videos):
    frames = decode(videos["bare"])
    stills(frames, "bare")
    errors, path = tip_offsets(frames, frame_rows(videos["bare_frames"]), videos["csv"], MJCF)
    print(f"end effector: image vs projection, max {errors.max():.2f} px, mean {errors.mean():.2f} px")
    assert errors.max() <= TIP_TOLERANCE_PX, errors.round(2)
    # The comparison means something only if the tip travels: over 20 px within the video.
    assert np.linalg.norm(path.max(axis=0) - path.min(axis=0)) > 20


def test_fmpy_result_of_the_fmu_pair_renders(fmu_paths, tmp_path):
    import fmpy
    from fmpy.util import write_csv

    container = fmpy_container(tmp_path / "loop.fmu", fmu_paths["controller"], fmu_paths["plant"], stop=0.5,
                               outputs=[("plant", "q1"), ("plant", "q2"), ("controller", "e1"), ("controller", "e2")])
    result = fmpy.simulate_fmu(str(container), stop_time=0.5, output_interval=1e-3)
    csv_path = tmp_path / "fmpy_loop.csv"
    write_csv(str(csv_path), result)
    out = run(RENDER, "--mjcf", MJCF, "--csv", csv_path, "--out", tmp_path, "--no-gif")
    s = probe(tmp_path / "fmpy_loop.mp4")["streams"][0]
    # fmpy writes both ends, 0 and 0.5 s: 501 samples of 1 ms, 0.501 s, 15 frames at 30 fps.
    assert s["codec_name"] == "h264" and int(s["nb_read_frames"]) == 15, (s, out.stdout)
    frames = decode(tmp_path / "fmpy_loop.mp4")
    stills(frames, "fmpy_loop")
    # The arm is there (saturated pixels, as above), and so is its reference: e was recorded, q_d = q + e.
    f = frames[-1].astype(int)
    assert (f.max(axis=2) - f.min(axis=2) > 60).sum() > 300
    assert ((f[..., 1] - f[..., 0] > 30) & (f[..., 1] - f[..., 2] > 10)).sum() > 300


def test_camera_of_the_mjcf(videos, tmp_path):
    """`--camera NAME` shoots from the MJCF's camera: the frames' camera is where the model puts it, and
    the tip still projects onto link 2's end."""
    xml = MJCF.read_text().replace('<light name="light"', '<camera name="front" pos="1 -4 1" xyaxes="1 0 0 0 0.2 1"/>\n    <light name="light"')
    mjcf = tmp_path / "two_link_arm_camera.xml"
    mjcf.write_text(xml)
    run(RENDER, "--mjcf", mjcf, "--csv", videos["csv"], "--out", tmp_path, "--camera", "front", "--no-reference", "--no-gif")
    rows = frame_rows(tmp_path / "rfismsc.frames.csv")
    model = mujoco.MjModel.from_xml_path(str(mjcf))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    cam = model.camera("front").id
    # The GL camera is the model's camera (float32 in MuJoCo's mjvGLCamera: 1e-5 m).
    np.testing.assert_allclose([float(rows[0][f"pos_{a}"]) for a in "xyz"], data.cam_xpos[cam], atol=1e-5)
    np.testing.assert_allclose([float(rows[0][f"forward_{a}"]) for a in "xyz"], -data.cam_xmat[cam].reshape(3, 3)[:, 2], atol=1e-5)
    frames = decode(tmp_path / "rfismsc.mp4")
    stills(frames, "camera_front")
    assert len(frames) == 60
    # This camera is nearer than the free one (about 4.1 m from the arm's plane, not 5.3 m): 141 px/m, so
    # the end cap lies 0.03 m = 4.2 px beyond the site; with the same 2 px of blur, 7 px rounded up.
    errors, _ = tip_offsets(frames, rows, videos["csv"], mjcf)
    print(f"--camera front: image vs projection, max {errors.max():.2f} px, mean {errors.mean():.2f} px")
    assert errors.max() <= 7.0, errors.round(2)


def test_bad_input_is_refused_with_the_field_named(videos, tmp_path):
    def refused(*args) -> str:
        r = subprocess.run([str(RENDER), *map(str, args)], capture_output=True, text=True)
        assert r.returncode != 0
        return r.stderr

    assert "--camera `side`" in refused("--mjcf", MJCF, "--csv", videos["csv"], "--out", tmp_path, "--camera", "side")
    assert "--width 641" in refused("--mjcf", MJCF, "--csv", videos["csv"], "--out", tmp_path, "--width", 641)
    assert "--fps 0" in refused("--mjcf", MJCF, "--csv", videos["csv"], "--out", tmp_path, "--fps", 0)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,q1\n0,0\n")
    assert "`q_elbow` or `q2`" in refused("--mjcf", MJCF, "--csv", bad, "--out", tmp_path)
