"""Write afmformats 0.18.7 reference values of one JPK file as JSON.

Usage::

    python jpk_expected.py FILE [--spring-constant K] [--sensitivity S] -o OUT.json

The output follows the schema of the shipped ``*.expected.json`` files
(``/work/shared/data/jpk/README.md``).  All data values, metadata and the
curve list come from ``afmformats.load_data(path, meta_override=...)``.  The
per-segment details (properties, channel selection, encoder, conversion
chain) come from afmformats' own ``JPKReader`` internals: the resolved
property map ``JPKReader._get_index_segment_properties``, the channel choice
``jpk_data.find_column_dat`` and the chain walk of ``jpk_data.load_dat_unit``
(re-done here on the same property map, without touching any data).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import pathlib
import sys
from typing import Any

import afmformats  # type: ignore[import-untyped]
import numpy as np
import numpy.typing as npt
from afmformats.afm_data import column_units  # type: ignore[import-untyped]
from afmformats.formats.fmt_jpk import jpk_data  # type: ignore[import-untyped]
from afmformats.formats.fmt_jpk.jpk_reader import ArchiveCache, JPKReader  # type: ignore[import-untyped]

REFERENCE = "afmformats 0.18.7, afmformats.load_data(path, meta_override=...)"
SAMPLE_RULE = (
    "indices 0..4, n-5..n-1, every 500th (0,500,...), and (start-1,start) of "
    "every segment after the first; [index, value]"
)
TIP_NOTE = (
    "not produced by afmformats; nanite preproc compute_tip_position: "
    "height (measured) + force / spring constant"
)
DEFAULT_SDIST = pathlib.Path("/tmp/afmsd/afmformats-0.18.7")
DATA_COLUMNS = ["force", "height (measured)", "height (piezo)", "time"]
CHANNEL_COLUMNS = ["force", "height (measured)", "height (piezo)"]
GRID_KEYS = [
    ("grid_index_x", "grid index x"),
    ("grid_index_y", "grid index y"),
    ("grid_shape_x", "grid shape x"),
    ("grid_shape_y", "grid shape y"),
    ("grid_size_x", "grid size x"),
    ("grid_size_y", "grid size y"),
    ("grid_center_x", "grid center x"),
    ("grid_center_y", "grid center y"),
]

Json = Any


def parse_number(text: str) -> int | float:
    """Parse a CLI number, keeping integer literals as int (as in the
    shipped ``meta_override``: ``{"spring constant": 12}``)."""
    try:
        return int(text)
    except ValueError:
        return float(text)


def plain(value: Any) -> Json:
    """Convert numpy scalars to Python scalars; keep everything else."""
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, pathlib.PurePath):
        return str(value)
    return value


def sdist_path(path: pathlib.Path, md5: str, sdist: pathlib.Path) -> str | None:
    """Path of the file inside the afmformats sdist (same name and md5)."""
    for sub in ("tests/data", "docs/data"):
        cand = sdist / sub / path.name
        if cand.is_file() and file_md5(cand) == md5:
            return f"{sub}/{path.name}"
    return None


def file_md5(path: pathlib.Path) -> str:
    return hashlib.md5(path.read_bytes()).hexdigest()


def sample_indices(n: int, starts: list[int]) -> list[int]:
    idx: set[int] = set(range(0, min(5, n)))
    idx.update(range(max(0, n - 5), n))
    idx.update(range(0, n, 500))
    for start in starts[1:]:
        idx.update((start - 1, start))
    return sorted(i for i in idx if 0 <= i < n)


def column_entry(
    name: str, data: npt.NDArray[Any], indices: list[int], stats: bool
) -> dict[str, Json]:
    entry: dict[str, Json] = {
        "unit": column_units[name],
        "length": int(len(data)),
        "samples": [[i, plain(data[i])] for i in indices],
    }
    if stats:
        entry["min"] = float(np.min(data))
        entry["max"] = float(np.max(data))
        entry["mean"] = float(np.mean(data))
        entry["argmin"] = int(np.argmin(data))
        entry["argmax"] = int(np.argmax(data))
    return entry


def channel_details(
    reader: JPKReader, index: int, segment: int, column: str
) -> dict[str, Json]:
    """Channel choice, encoder and conversion chain as afmformats uses them.

    Mirrors ``JPKReader.get_data`` (channel choice) and
    ``jpk_data.load_dat_raw``/``load_dat_unit`` (encoder lookup, chain walk)
    on afmformats' resolved property map of this (curve, segment).
    """
    prop = reader._get_index_segment_properties(index, segment)
    p_seg = reader.get_index_segment_path(index, segment)
    loc_list = [ff for ff in reader.files if ff.count(p_seg)]
    name, slot, dat = jpk_data.find_column_dat(loc_list, column)
    arc = ArchiveCache.get(reader.path)
    dat_bytes = arc.getinfo(dat).file_size

    encoder: dict[str, Json] = {}
    for field in ("type", "scaling.multiplier", "scaling.offset"):
        encoder[field] = plain(
            jpk_data.get_property(
                description=f"{name} {field} in {dat}",
                keys=[
                    f"channel.{name}.data.encoder.{field}",
                    f"channel.{name}.encoder.{field}",
                ],
                properties=prop,
            )
        )

    conv = f"channel.{name}.conversion-set"
    base = prop[f"{conv}.conversions.base"]
    steps: list[dict[str, Json]] = []
    curslot = slot
    while curslot != base:
        nxt = prop[f"{conv}.conversion.{curslot}.base-calibration-slot"]
        steps.append(
            {
                "slot": curslot,
                "multiplier": plain(
                    prop[f"{conv}.conversion.{curslot}.scaling.multiplier"]
                ),
                "offset": plain(prop[f"{conv}.conversion.{curslot}.scaling.offset"]),
                "base-calibration-slot": nxt,
            }
        )
        curslot = nxt
    steps.reverse()
    return {
        "channel": name,
        "slot": slot,
        "dat": dat,
        "dat_bytes": int(dat_bytes),
        "encoder": encoder,
        "base": base,
        "steps_applied_in_order": steps,
    }


def build(
    path: pathlib.Path, meta_override: dict[str, int | float], sdist: pathlib.Path
) -> dict[str, Json]:
    md5 = file_md5(path)
    reader = JPKReader(path)
    reader.set_metadata(meta_override)
    # afmformats' public loader: the reference for data and metadata
    afm_list = afmformats.load_data(path, meta_override=dict(meta_override))

    out: dict[str, Json] = {
        "file": path.name,
        "sdist_path": sdist_path(path, md5, sdist),
        "md5": md5,
        "size_bytes": path.stat().st_size,
        "reference": REFERENCE,
        "meta_override": dict(meta_override),
        "hierarchy": reader.hierarchy,
        "imaging_mode": reader.get_imaging_mode(),
        "n_curves": len(afm_list),
        "sample_rule": SAMPLE_RULE,
    }
    enums = [int(e) for e in reader.get_index_numbers()]
    curves: list[dict[str, Json]] = []
    for list_index, fdist in enumerate(afm_list):
        md = fdist.metadata
        enum = int(md["enum"])
        index = enums.index(enum)
        segs = reader.get_index_segment_numbers(index)
        segments: list[dict[str, Json]] = []
        start = 0
        starts: list[int] = []
        for seg in segs:
            smd = reader.get_metadata(index, seg)
            prop = reader._get_index_segment_properties(index, seg)
            npts = int(smd["point count"])
            starts.append(start)
            segments.append(
                {
                    "segment": seg,
                    "path": reader.get_index_segment_path(index, seg),
                    "style": prop.get("force-segment-header.settings.style"),
                    "segment_settings_type": prop.get(
                        "force-segment-header.settings.segment-settings.type"
                    ),
                    "num_points": npts,
                    "duration": plain(smd["duration"]),
                    "start_index": start,
                    "spring_constant": plain(smd["spring constant"]),
                    "sensitivity": plain(smd["sensitivity"]),
                    "channels": {
                        col: channel_details(reader, index, seg, col)
                        for col in CHANNEL_COLUMNS
                    },
                }
            )
            start += npts

        curve: dict[str, Json] = {
            "list_index": list_index,
            "enum": enum,
            "zip_prefix": reader.get_index_path(index),
            "spring_constant": plain(md["spring constant"]),
            "sensitivity": plain(md["sensitivity"]),
            "segment_point_counts": [s["num_points"] for s in segments],
            "point_count": int(md["point count"]),
            "segments": segments,
            "position_x": plain(md["position x"]),
            "position_y": plain(md["position y"]),
        }
        for json_key, md_key in GRID_KEYS:
            if md_key in md:
                curve[json_key] = plain(md[md_key])

        metadata: dict[str, Json] = {}
        for key in md:
            value = md[key]  # __getitem__ evaluates lazy values (z range)
            if key == "path":
                value = pathlib.Path(str(value)).name
            metadata[key] = plain(value)
        curve["metadata"] = metadata

        n = len(fdist)
        indices = sample_indices(n, starts)
        columns: dict[str, Json] = {}
        for col in DATA_COLUMNS:
            columns[col] = column_entry(col, np.asarray(fdist[col]), indices, True)
        columns["segment"] = column_entry(
            "segment", np.asarray(fdist["segment"]), indices, False
        )
        tip = fdist["height (measured)"] + fdist["force"] / md["spring constant"]
        columns["tip position"] = column_entry("tip position", tip, indices, True)
        columns["tip position"]["note"] = TIP_NOTE
        curve["columns"] = columns
        curves.append(curve)
    out["curves"] = curves
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file", type=pathlib.Path)
    parser.add_argument("--spring-constant", type=parse_number, default=None)
    parser.add_argument("--sensitivity", type=parse_number, default=None)
    parser.add_argument("--sdist", type=pathlib.Path, default=DEFAULT_SDIST)
    parser.add_argument("-o", "--output", type=pathlib.Path, required=True)
    args = parser.parse_args(argv)

    meta_override: dict[str, int | float] = {}
    if args.spring_constant is not None:
        meta_override["spring constant"] = args.spring_constant
    if args.sensitivity is not None:
        meta_override["sensitivity"] = args.sensitivity
    result = build(args.file.resolve(), meta_override, args.sdist)
    with args.output.open("w") as fd:
        json.dump(result, fd, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
