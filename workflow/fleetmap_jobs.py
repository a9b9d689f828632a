"""The jobs of a fleetmap batch, and the resources each stage asks for.

Used by workflow/Snakefile; plain Python, so that tests can call it too.
"""

import os
import re
import struct
import subprocess

import yaml

# A job's name names its results folder: RESULTS/<name>/.
NAME_PATTERN = r"[A-Za-z0-9][A-Za-z0-9_-]{0,63}"
_NAME = re.compile(NAME_PATTERN + r"\Z")
PHOTO_SUFFIXES = (".jpg", ".jpeg", ".png", ".tif", ".tiff")

# Peak memory per stage, MB, with room to spare over what was measured on
# this machine (`/usr/bin/time -f %M`, fleetmap run --only STAGE on
# tests/data/belmonte_small.yaml, 2026-12-18): plan 68 MB, simulate 65 MB,
# capture 217 MB, report 132 MB. Capture and simulate grow with the field;
# the mosaic with its photos (below).
MEM_MB = {"plan": 500, "simulate": 1000, "capture": 2000, "report": 1000}

# The mosaic's peak memory: a base and a share of every photo's pixels.
# Measured: Seneca's 167 photos of 9.7 MP, 1 310 MB; belmonte_small's 79
# of 0.3 MP, 282 MB (`fleetmap mosaic`, 2026-12-18). 300 MB plus 0.62 MB a
# megapixel fits both; the request adds a quarter for safety.
MOSAIC_BASE_MB = 300
MOSAIC_MB_PER_MEGAPIXEL = 0.62
# Time: Seneca's 167 photos took 39 to 59 s on 2 cores, 0.36 s a photo of
# 9.7 MP at most; the limit asked of Slurm is five times that, plus 10 min.
MOSAIC_S_PER_MEGAPIXEL = 0.037


# The mission's stages, one rule each, in the order fleetmap runs them.
MISSION_STAGES = ["plan", "simulate", "capture", "mosaic", "report"]

# The files each stage writes that the next reads or a user opens, in the
# results folder of its job (the per-vehicle files, named by the mission's
# ids, are not listed: the folder is replaced as a whole). `report_images`
# is the report of a photo folder (`fleetmap mosaic --images`).
STAGE_OUTPUTS = {
    "plan": ["plan/waypoints.csv", "plan/mission.kml", "plan/partition.geojson",
             "plan/paths.geojson"],
    "simulate": ["flight/metrics.csv", "flight/missed_cells.geojson", "flight/table_a1.csv"],
    "capture": ["geo.txt", "gcp_list.txt", "truth/cameras.csv", "truth/markers.csv"],
    "mosaic": ["map/mosaic.tif", "map/quality.json"],
    "report": ["report/index.html", "report/flight_metrics.csv", "report/timing.csv"],
    "report_images": ["report/index.html"],
}


class JobsError(Exception):
    """A jobs folder that cannot be run: the message names the file."""


def check_stage_listing(listing, source="fleetmap --list-stages"):
    """Raises JobsError unless MISSION_STAGES and STAGE_OUTPUTS agree with
    fleetmap's own stage table (`listing`, what --list-stages prints: a
    line a stage, its name and its outputs in OUT, tab-separated)."""
    table = [line.split("\t") for line in listing.splitlines() if line.strip()]
    names = [row[0] for row in table]
    if names != MISSION_STAGES:
        raise JobsError(f"{source} gives the stages {names}, the workflow's rules are "
                        f"{MISSION_STAGES}: workflow/fleetmap_jobs.py is out of date")
    entries = {row[0]: row[1:] for row in table}
    entries["report_images"] = entries["report"]
    for stage, files in STAGE_OUTPUTS.items():
        if stage not in entries:
            raise JobsError(f"workflow/fleetmap_jobs.py: STAGE_OUTPUTS['{stage}'] names no stage "
                            f"of {source} ({', '.join(names)})")
        for f in files:
            if f.split("/")[0] not in entries[stage]:
                raise JobsError(f"workflow/fleetmap_jobs.py: {f} is not among what stage "
                                f"{stage} writes ({', '.join(entries[stage])}, by {source})")


def check_stages(fleetmap):
    """check_stage_listing on what the binary `fleetmap` prints."""
    try:
        done = subprocess.run([fleetmap, "--list-stages"], capture_output=True, text=True,
                              timeout=60, check=True)
    except (OSError, subprocess.SubprocessError) as e:
        raise JobsError(f"{fleetmap} --list-stages: {e}") from e
    check_stage_listing(done.stdout, f"{fleetmap} --list-stages")


class Job:
    def __init__(self, name, kind, path, inputs):
        self.name = name
        self.kind = kind      # "mission" or "photos"
        self.path = path      # the mission file, or the photo folder
        self.inputs = inputs  # every file the first stage reads


def _field_file(mission):
    """The field file a mission names, or None. A mission that does not
    parse is left to fleetmap, whose error then fails that job alone."""
    try:
        with open(mission, encoding="utf-8") as f:
            doc = yaml.safe_load(f)
        name = doc["field"]["file"]
    except Exception:  # noqa: BLE001: any error is fleetmap's to report
        return None
    if not isinstance(name, str):
        return None
    path = os.path.join(os.path.dirname(mission), name)
    return path if os.path.isfile(path) else None


def find_jobs(folder):
    """name -> Job for every JOBS/<name>.yaml (or .yml) and JOBS/<name>/images/."""
    folder = os.path.abspath(folder)
    if not os.path.isdir(folder):
        raise JobsError(f"{folder}: not a folder of jobs")
    jobs, bad = {}, []
    for entry in sorted(os.listdir(folder)):
        path = os.path.join(folder, entry)
        stem, suffix = os.path.splitext(entry)
        if os.path.isfile(path) and suffix.lower() in (".yaml", ".yml"):
            name, kind = stem, "mission"
            field = _field_file(path)
            inputs = [path] + ([field] if field else [])
        elif os.path.isdir(os.path.join(path, "images")):
            name, kind, inputs = entry, "photos", [os.path.join(path, "images")]
            path = inputs[0]
        else:
            continue
        if not _NAME.match(name):
            bad.append(f"{os.path.join(folder, entry)}: a job's name is 1 to 64 of "
                       "A-Z a-z 0-9 _ - (starting with a letter or digit), since it "
                       "names its results folder")
            continue
        if name.lower() in (n.lower() for n in jobs):
            bad.append(f"{os.path.join(folder, entry)}: a second job named '{name}' "
                       "(names are compared without regard to case)")
            continue
        jobs[name] = Job(name, kind, path, inputs)
    if bad:
        raise JobsError("\n".join(bad))
    if not jobs:
        raise JobsError(f"{folder}: no jobs (expected <name>.yaml mission files or "
                        "<name>/images/ photo folders)")
    return jobs


def names_pattern(jobs):
    """A regular expression matching exactly these names (none: nothing)."""
    return "|".join(re.escape(n) for n in sorted(jobs)) or "(?!x)x"


def photo_files(folder):
    """Every photo in the folder, sorted (what `fleetmap mosaic --images` reads)."""
    return sorted(os.path.join(folder, n) for n in os.listdir(folder)
                  if n.lower().endswith(PHOTO_SUFFIXES))


def _jpeg_size(path):
    """(width, height) from a JPEG's frame header, or None."""
    try:
        with open(path, "rb") as f:
            if f.read(2) != b"\xff\xd8":
                return None
            while True:
                marker = f.read(2)
                if len(marker) < 2 or marker[0] != 0xFF:
                    return None
                length = struct.unpack(">H", f.read(2))[0]
                if 0xC0 <= marker[1] <= 0xCF and marker[1] not in (0xC4, 0xC8, 0xCC):
                    h, w = struct.unpack(">xHH", f.read(5))
                    return w, h
                f.seek(length - 2, os.SEEK_CUR)
    except (OSError, struct.error):
        return None


_MEGAPIXELS = {}  # folder -> megapixels, once its photos are there


def photo_megapixels(folder):
    """The photos' pixels in the folder, in millions (12 MP for a photo
    whose size its header does not give, as a common drone camera's);
    None while the folder is not there. Read once per folder: the memory
    and the time limit both ask."""
    if folder in _MEGAPIXELS:
        return _MEGAPIXELS[folder]
    total = 0.0
    try:
        names = os.listdir(folder)
    except OSError:
        return None
    for n in names:
        if not n.lower().endswith(PHOTO_SUFFIXES):
            continue
        size = _jpeg_size(os.path.join(folder, n))
        total += size[0] * size[1] / 1e6 if size else 12.0
    _MEGAPIXELS[folder] = total
    return total


def mosaic_mem_mb(folder):
    mp = photo_megapixels(str(folder))
    if mp is None:  # not there yet: a mid-sized survey's
        mp = 2000.0
    return int(1.25 * (MOSAIC_BASE_MB + MOSAIC_MB_PER_MEGAPIXEL * mp))


def mosaic_runtime_min(folder):
    mp = photo_megapixels(str(folder))
    if mp is None:
        mp = 2000.0
    return int(10 + 5 * MOSAIC_S_PER_MEGAPIXEL * mp / 60)
