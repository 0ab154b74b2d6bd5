"""`python -m pipeline.demos`: the synthetic demonstrations, as the CSVs we ship or a video.

`conf/demo/recordings/` holds the one-pump and two-pump swing-ups and the balancing data the
synthetic demonstrator records with seed 0, in the documented format (header t,theta,x; s, rad,
m; 60 Hz). They are examples of the format and fixed inputs, whatever the seed:

    python -m pipeline.run demo=two_pump demo.path=conf/demo/recordings/two_pump.csv \
        demo.balance_path=conf/demo/recordings/balancing.csv

This command regenerates them (a test checks they are what the demonstrator records).

    python -m pipeline.demos video swing.mp4    # then: python -m pipeline.run demo.video.path=...

renders the demonstrator's noise-free swing-up as a side-on video with the two markers
`conf/demo/video/default.yaml` expects (`pipeline.video_render`); `--still` also writes one
frame as a PNG (docs/video.md shows one).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from pipeline import atomic
from pipeline.config import compose
from pipeline.errors import exit_on_input_error
from pipeline.project import PROJECT_ROOT
from pipeline.steps.demonstrate import demonstrate, designed_swing_up
from pipeline.video_render import Scene, frame_at, write_still, write_video

RECORDINGS = PROJECT_ROOT / "conf" / "demo" / "recordings"
DEMOS = ("one_pump", "two_pump")


def write_demos(folder: Path = RECORDINGS, seed: int = 0) -> list[Path]:
    """Record each demo config's swing-up (`<name>.csv`) and the balancing data into `folder`.

    The balancing data do not depend on the swing-up demonstrated, so there is one file.
    """
    folder = Path(folder)
    written = []
    for name in DEMOS:
        config = compose([f"demo={name}", f"seed={seed}", "tracking=off"])
        with tempfile.TemporaryDirectory() as job:
            swing, balance = demonstrate(config, Path(job))
            atomic.write_bytes(folder / f"{name}.csv", swing.read_bytes())
            written.append(folder / f"{name}.csv")
            if name == DEMOS[0]:
                atomic.write_bytes(folder / "balancing.csv", balance.read_bytes())
                written.append(folder / "balancing.csv")
    return written


def write_demo_video(out: Path, demo: str = DEMOS[0], scene: Scene | None = None,
                     still: Path | None = None, still_at_s: float = 0.0) -> str:
    """Render demo config `demo`'s noise-free swing-up as a video at `out` (filmed as `scene`
    says, None: Scene's defaults; the frame at `still_at_s` as a PNG at `still`); the line
    saying what it wrote."""
    scene = scene or Scene()
    swing = designed_swing_up(compose([f"demo={demo}", "tracking=off"]))
    if still is not None:
        write_still(still, frame_at(scene, swing.t, swing.theta, swing.x, still_at_s))
    write_video(out, scene, swing.t, swing.theta, swing.x)
    frames = int(swing.t[-1] * scene.fps) + 1
    return (f"{out}: the {demo} demonstration, {frames} frames at {scene.fps:g} fps "
            f"({scene.width}x{scene.height}); learn from it with "
            f"python -m pipeline.run demo.video.path={out}")


def _parser() -> argparse.ArgumentParser:
    """The command line: CSVs by default, `video OUT` for a video."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.demos",
                                     description="Write the synthetic demonstrations as CSVs, "
                                                 "or (video OUT) one as a video.")
    parser.add_argument("--out", type=Path, default=RECORDINGS, help="folder for the CSVs")
    parser.add_argument("--seed", type=int, default=0, help="seed of the recording noise")
    video = parser.add_subparsers(dest="command").add_parser(
        "video", help="render a demonstration video (side-on, two coloured markers)")
    video.add_argument("path", type=Path, help="the video file: .mp4 (MPEG-4) or .avi (MJPEG)")
    video.add_argument("--demo", choices=DEMOS, default=DEMOS[0], help="the swing-up filmed")
    video.add_argument("--fps", type=float, default=Scene.fps, help="frames a second")
    video.add_argument("--blur", action="store_true", help="motion blur (a 180° shutter)")
    video.add_argument("--noise", type=float, default=0.0, help="image noise, 8-bit levels")
    video.add_argument("--clutter", action="store_true", help="shapes in the background")
    video.add_argument("--still", type=Path, help="also write one frame as this PNG")
    video.add_argument("--still-at", type=float, default=0.5, help="the frame's time [s]")
    return parser


@exit_on_input_error
def main(argv: list[str] | None = None) -> None:
    """Write the recordings and list them, or render the video and say what it wrote."""
    args = _parser().parse_args(argv)
    if args.command == "video":
        scene = Scene(fps=args.fps, blur=args.blur, noise_std=args.noise, clutter=args.clutter)
        print(write_demo_video(args.path, args.demo, scene, args.still, args.still_at))
        return
    for path in write_demos(args.out, args.seed):
        print(path)


if __name__ == "__main__":
    main()
