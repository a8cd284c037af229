"""What the studies share (scripts/memory-study, ray-study, leap-study): the volumes and views,
the scene of a point, one `dmvr render` with its statistics, resumable CSV files
and grouped bar charts."""
import csv
import hashlib
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# name: (base scene, patch of the scene)
VOLUMES = {
    "neghip": ("volume_neghip_persp.json", {}),
    "headsq": ("volume_headsq_interval_persp.json", {}),
    "headsq256": ("volume_headsq_interval_persp.json", {"volume": {"resample": 256}}),
}
ELEVATION = 20
COLOURS = ["#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f", "#edc948", "#b07aa1",
           "#ff9da7", "#9c755f", "#bab0ac", "#17becf", "#1f3a5f", "#8c564b"]


def views(count):
    """Azimuths in degrees, evenly round the volume, at ELEVATION."""
    return [round(360 * i / count) for i in range(count)]


def dmvr_program(study):
    """DMVR_BIN (default build/bin/dmvr), checked; DMVR_DATA defaults to ../shared/data."""
    dmvr = os.environ.get("DMVR_BIN", os.path.join(ROOT, "build", "bin", "dmvr"))
    if not os.access(dmvr, os.X_OK):
        sys.exit(f"{study}: {dmvr} not found (build it, or set DMVR_BIN)")
    os.environ.setdefault("DMVR_DATA", os.path.join(os.path.dirname(ROOT), "shared", "data"))
    return dmvr


def scene_for(volume, azimuth, size, directory, volumes=VOLUMES, hardware=None):
    """The scene of `volume` (a key of `volumes`) at `azimuth`, size x size pixels, with the
    `hardware` block if given, written into `directory`."""
    base, patch = volumes[volume]
    base_path = os.path.join(ROOT, "assets", "scenes", base)
    with open(base_path) as f:
        scene = json.load(f)
    # Beside the base scene if it is there, else in $DMVR_DATA/volumes.
    name = scene["volume"]["file"]
    beside = os.path.normpath(os.path.join(os.path.dirname(base_path), name))
    scene["volume"]["file"] = beside if os.path.exists(beside) else \
        os.path.join("volumes", os.path.basename(name))
    for key, value in patch.items():
        scene.setdefault(key, {}).update(value)
    scene["camera"].update({"width": size, "height": size})
    scene["camera"]["orbit"].update({"azimuth": azimuth, "elevation": ELEVATION})
    if hardware:
        scene["hardware"] = hardware
    path = os.path.join(directory, f"{volume}_{azimuth}.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    return path


def surface_files_beside(scene, scene_path):
    """A displacement scene's map and patch files as absolute paths where they are beside
    `scene_path` (so that a copy elsewhere finds them); else left for $DMVR_DATA."""
    for block, key in ((scene["surface"].get("map", {}), "file"), (scene["surface"], "patches")):
        if key in block:
            beside = os.path.normpath(os.path.join(os.path.dirname(scene_path), block[key]))
            if os.path.exists(beside):
                block[key] = beside


def render(study, dmvr, scene, options, directory, model="rtl"):
    """`dmvr render SCENE --model MODEL OPTIONS`: its --stats and the image's MD5."""
    image = os.path.join(directory, "out.png")
    stats_file = os.path.join(directory, "stats.json")
    cmd = [dmvr, "render", scene, "--model", model, "-o", image, "--stats", stats_file] + options
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"{study}: {' '.join(cmd)} failed:\n{done.stderr}")
    with open(stats_file) as f:
        stats = json.load(f)
    with open(image, "rb") as f:
        md5 = hashlib.md5(f.read()).hexdigest()
    return stats, md5


def read_rows(study, csv_path, columns):
    """The rows of a results CSV (none if it is missing or empty); its header must be
    `columns`."""
    if not (os.path.exists(csv_path) and os.path.getsize(csv_path) > 0):
        return None
    with open(csv_path, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
    if reader.fieldnames != columns:
        sys.exit(f"{study}: {csv_path}: its columns are not this study's; delete it")
    return rows


def write_rows(csv_path, columns, rows):
    """Replaces the CSV with `rows` (written beside it and renamed)."""
    with open(csv_path + ".partial", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(csv_path + ".partial", csv_path)


def write_text(path, text):
    with open(path + ".partial", "w") as f:
        f.write(text)
    os.replace(path + ".partial", path)


def bar_chart(path, title, unit, series, groups, value, palette):
    """Grouped bars: one group per `groups` entry, one bar per `series` entry (coloured by its
    place in `palette`, so that a series looks alike in every chart)."""
    width, height, left, top, bottom = 760, 340, 60, 40, 90
    values = [[value(g, s) for s in series] for g in groups]
    colour = {m: COLOURS[i % len(COLOURS)] for i, m in enumerate(palette)}
    largest = max([v for vs in values for v in vs if v is not None] + [1e-9])
    # Four grid steps of 1, 2, 2.5 or 5 times a power of ten, so the labels are exact.
    magnitude = 10 ** math.floor(math.log10(largest / 4))
    step = next(m * magnitude for m in (1, 2, 2.5, 5, 10) if 4 * m * magnitude >= largest)
    top_value = 4 * step
    scale = (height - top - bottom) / top_value
    group_w = (width - left - 20) / max(len(groups), 1)
    bar_w = group_w * 0.8 / max(len(series), 1)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="sans-serif" font-size="11">',
           f'<text x="{width / 2}" y="20" text-anchor="middle" font-size="14">{title}</text>',
           f'<line x1="{left}" y1="{height - bottom}" x2="{width - 20}" y2="{height - bottom}" '
           'stroke="black"/>']
    for k in range(5):
        v = top_value * k / 4
        y = height - bottom - v * scale
        out.append(f'<text x="{left - 5}" y="{y + 4}" text-anchor="end">{v:.4g}</text>')
        out.append(f'<line x1="{left}" y1="{y}" x2="{width - 20}" y2="{y}" stroke="#ddd"/>')
    out.append(f'<text x="15" y="{top + (height - top - bottom) / 2}" '
               f'transform="rotate(-90 15 {top + (height - top - bottom) / 2})" '
               f'text-anchor="middle">{unit}</text>')
    for gi, g in enumerate(groups):
        x0 = left + gi * group_w + group_w * 0.1
        for si, v in enumerate(values[gi]):
            if v is None:
                continue
            x = x0 + si * bar_w
            h = v * scale
            out.append(f'<rect x="{x:.1f}" y="{height - bottom - h:.1f}" width="{bar_w - 2:.1f}" '
                       f'height="{h:.1f}" fill="{colour[series[si]]}">'
                       f'<title>{g} {series[si]}: {v:.3f}</title></rect>')
        out.append(f'<text x="{x0 + group_w * 0.4:.1f}" y="{height - bottom + 15}" '
                   f'text-anchor="middle">{g}</text>')
    for si, s in enumerate(series):
        x = left + (si % 3) * 230
        y = height - bottom + 35 + (si // 3) * 16
        out.append(f'<rect x="{x}" y="{y - 9}" width="10" height="10" fill="{colour[s]}"/>')
        out.append(f'<text x="{x + 14}" y="{y}">{s}</text>')
    out.append("</svg>")
    write_text(path, "\n".join(out) + "\n")
