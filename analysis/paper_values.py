"""The paper's numbers, read from data/paper_values.json (the one source; C++ reads the same file
through a header CMake generates).  `PAPER[name]` is the value, `SOURCE[name]` where the paper
gives it."""
import json
from pathlib import Path

_FILE = Path(__file__).resolve().parent.parent / "data" / "paper_values.json"
_DATA = json.loads(_FILE.read_text())["values"]
PAPER = {k: v["value"] for k, v in _DATA.items()}
SOURCE = {k: v["source"] for k, v in _DATA.items()}
UNITS = {k: v["units"] for k, v in _DATA.items()}


def text(name, fmt="{:g}", scale=1.0, suffix=""):
    """The value as the paper writes it, e.g. text('contact_fraction', '{:.4g}', 100, ' %')."""
    return fmt.format(PAPER[name] * scale) + suffix
