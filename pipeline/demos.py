"""`python -m pipeline.demos`: the synthetic demonstrations, written as the CSVs we ship.

`conf/demo/recordings/` holds the one-pump and two-pump swing-ups and the balancing data the
synthetic demonstrator records with seed 0, in the documented format (header t,theta,x; s, rad,
m; 60 Hz). They are examples of the format and fixed inputs, whatever the seed:

    python -m pipeline.run demo=two_pump demo.path=conf/demo/recordings/two_pump.csv \
        demo.balance_path=conf/demo/recordings/balancing.csv

This command regenerates them (a test checks they are what the demonstrator records).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from pipeline import atomic
from pipeline.config import compose
from pipeline.errors import exit_on_input_error
from pipeline.project import PROJECT_ROOT
from pipeline.steps.demonstrate import demonstrate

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


@exit_on_input_error
def main(argv: list[str] | None = None) -> None:
    """Write the recordings and list them."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.demos",
                                     description="Write the synthetic demonstrations as CSVs.")
    parser.add_argument("--out", type=Path, default=RECORDINGS, help="folder for the CSVs")
    parser.add_argument("--seed", type=int, default=0, help="seed of the recording noise")
    args = parser.parse_args(argv)
    for path in write_demos(args.out, args.seed):
        print(path)


if __name__ == "__main__":
    main()
