"""map_server maps on the client side: read a YAML and its image into a scene's `map` object
(the rules of Nav2's map_io, as the server applies them), or upload both to the map store."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import httpx
import yaml

_KEYS = {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"}


def _read_pgm(data: bytes) -> tuple[int, int, int, list[int]]:
    """Width, height, maxval and grey levels (top row first) of a binary or ASCII PGM."""
    magic = data[:2]
    if magic not in (b"P5", b"P2"):
        raise ValueError("image: not a PGM (P5 or P2)")
    tokens: list[bytes] = []
    pos = 2
    while len(tokens) < 3:
        while pos < len(data) and data[pos : pos + 1].isspace():
            pos += 1
        if data[pos : pos + 1] == b"#":
            while pos < len(data) and data[pos : pos + 1] != b"\n":
                pos += 1
            continue
        start = pos
        while pos < len(data) and not data[pos : pos + 1].isspace():
            pos += 1
        tokens.append(data[start:pos])
    w, h, maxval = (int(t) for t in tokens)
    if magic == b"P2":
        levels = [int(t) for t in data[pos:].split()][: w * h]
    else:
        pos += 1  # the single whitespace after maxval
        step = 2 if maxval > 255 else 1
        raw = data[pos : pos + w * h * step]
        levels = list(raw) if step == 1 else [raw[i] << 8 | raw[i + 1] for i in range(0, len(raw), 2)]
    if len(levels) != w * h:
        raise ValueError("image: truncated pixel data")
    return w, h, maxval, levels


def _read_image(path: Path) -> tuple[int, int, list[tuple[float, float, float, float]], bool]:
    """Width, height, RGBA in [0, 1] (top row first) and whether there is alpha."""
    data = path.read_bytes()
    if data[:2] in (b"P5", b"P2"):
        w, h, maxval, levels = _read_pgm(data)
        return w, h, [(v / maxval,) * 3 + (1.0,) for v in levels], False
    try:
        from PIL import Image  # optional: pip install hplsv-client[png]
    except ImportError as e:
        raise ValueError("image: PNG maps need Pillow (pip install 'hplsv-client[png]')") from e
    with Image.open(path) as im:
        alpha = "A" in im.getbands()
        rgba = im.convert("RGBA")
        px = [tuple(c / 255.0 for c in p) for p in rgba.getdata()]
        return im.width, im.height, px, alpha


def load_map(yaml_path: str | os.PathLike[str]) -> dict[str, Any]:
    """A scene's `map` object from a map_server YAML and the image it names."""
    yaml_path = Path(yaml_path)
    meta = yaml.safe_load(yaml_path.read_text())
    if not isinstance(meta, dict):
        raise ValueError("yaml: not a mapping")
    unknown = set(meta) - _KEYS
    if unknown:
        raise ValueError(f"yaml: unknown keys {sorted(unknown)}")
    origin = [float(v) for v in meta["origin"]]
    if len(origin) != 3:
        raise ValueError("origin: must have 3 values [x, y, yaw]")
    if origin[2] != 0.0:
        raise ValueError("origin[2]: rotated maps are not supported (yaw must be 0)")
    negate = bool(int(meta["negate"])) if not isinstance(meta["negate"], bool) else meta["negate"]
    occ_t, free_t = float(meta["occupied_thresh"]), float(meta["free_thresh"])
    mode = meta.get("mode", "trinary")
    image = Path(meta["image"])
    if not image.is_absolute():
        image = yaml_path.parent / image
    w, h, px, has_alpha = _read_image(image)
    data = [0] * (w * h)
    for k, (r, g, b, a) in enumerate(px):
        y, x = divmod(k, w)
        shade = (r + g + b + a) / 4 if (mode == "trinary" and has_alpha) else (r + g + b) / 3
        occ = shade if negate else 1.0 - shade
        if mode == "trinary":
            cell = 100 if occ > occ_t else 0 if occ < free_t else -1
        elif mode == "scale":
            if has_alpha and a < 1.0:
                cell = -1
            elif occ > occ_t:
                cell = 100
            elif occ < free_t:
                cell = 0
            else:
                cell = int(round((occ - free_t) / (occ_t - free_t) * 100.0))
        elif mode == "raw":
            v = math.floor(shade * 255 + 0.5)
            cell = v if 0 <= v <= 100 else -1
        else:
            raise ValueError(f"mode: {mode!r} is not trinary, scale or raw")
        # the image's top row is the map's highest y
        data[(h - 1 - y) * w + x] = cell
    return {
        "width": w,
        "height": h,
        "resolution": float(meta["resolution"]),
        "origin": {"x": origin[0], "y": origin[1]},
        "data": data,
    }


def upload_map(
    base_url: str,
    name: str,
    yaml_path: str | os.PathLike[str],
    token: str | None = None,
    timeout: float = 30.0,
) -> dict[str, Any]:
    """Stores a map_server map as `name` (`PUT /v1/maps/{name}`); returns the server's MapInfo."""
    yaml_path = Path(yaml_path)
    meta = yaml.safe_load(yaml_path.read_text())
    image = Path(meta["image"])
    if not image.is_absolute():
        image = yaml_path.parent / image
    headers = {"Authorization": f"Bearer {token}"} if token else {}
    files = {
        "yaml": ("map.yaml", yaml_path.read_bytes(), "application/yaml"),
        "image": (image.name, image.read_bytes(), "application/octet-stream"),
    }
    r = httpx.put(f"{base_url}/v1/maps/{name}", files=files, headers=headers, timeout=timeout)
    if r.status_code not in (200, 201):
        raise RuntimeError(f"PUT /v1/maps/{name}: {r.status_code} {r.text}")
    return r.json()
