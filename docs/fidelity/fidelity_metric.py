"""The render-fidelity metric of Khronos' glTF Render Fidelity and <model-viewer>, and the
image files the fidelity harness (fidelity.py) reads and writes, in Python 3 + numpy only.

The metric, as google/model-viewer computes it in packages/render-fidelity-tools/src/
common.ts (ImageComparator.analyze, toDecibel, MAX_COLOR_DISTANCE, FIDELITY_TEST_THRESHOLD)
with pixelmatch's colorDelta (its third_party/pixelmatch/color-delta.ts, from
mapbox/pixelmatch's index.js):

  - both images are 8-bit RGBA; each pixel is blended on white by its alpha
    (c' = 255 + (c - 255) * a / 255), then converted to YIQ (Kotsarenko and Ramos 2010),
    and delta = 0.5053 dY^2 + 0.299 dI^2 + 0.1957 dQ^2 (already a squared distance; its
    largest possible value over all colour pairs is 35215);
  - over the model's pixels, rms = sqrt(mean(delta^2)) / 35215;
  - in decibels 10 log10(rms) (toDecibel is `10 * Math.log10(value)`: the ratio is of a
    squared distance, so 10, not 20); identical images give -inf;
  - a scenario passes at or below -22 dB (FIDELITY_TEST_THRESHOLD; a larger value fails).

model-viewer counts a pixel when the candidate's alpha is non-zero (its renders have a
transparent background). Here both renders are opaque (the environment is visible behind
the model, alpha 255), and the model's pixels are a mask: where either renderer's camera
rays hit the model (octrace's depth AOV > 0, Cycles' film alpha > 0).

Also here: an EXR reader (scanline files; no, ZIPS or ZIP compression; half, float or
uint channels: what octrace and Blender write), linear to 8-bit sRGB, a PNG writer and a
Radiance .hdr writer (flat RGBE scanlines, for the harness's test environment)."""
import struct
import zlib

import numpy as np

MAX_COLOR_DISTANCE = 35215.0
PASS_DB = -22.0


class FidelityError(Exception):
    """A one-line error naming the file it is about."""

    def __init__(self, path, what):
        super().__init__(f"{path}: {what}")


def blend_on_white(c, a):
    """pixelmatch's blend: a colour channel c (0..255) of alpha a (0..1) over white."""
    return 255.0 + (c - 255.0) * a


def rgb_to_yiq(r, g, b):
    y = r * 0.29889531 + g * 0.58662247 + b * 0.11448223
    i = r * 0.59597799 - g * 0.27417610 - b * 0.32180189
    q = r * 0.21147017 - g * 0.52261711 + b * 0.31114694
    return y, i, q


def color_delta(img1, img2):
    """pixelmatch's colorDelta for every pixel of two RGBA images (..., 4) of 0..255."""
    a = np.asarray(img1, dtype=np.float64)
    b = np.asarray(img2, dtype=np.float64)
    if a.shape != b.shape or a.shape[-1] != 4:
        raise ValueError(f"images must be RGBA of one shape, not {a.shape} and {b.shape}")
    a1, a2 = a[..., 3] / 255.0, b[..., 3] / 255.0
    y1, i1, q1 = rgb_to_yiq(*(blend_on_white(a[..., k], a1) for k in range(3)))
    y2, i2, q2 = rgb_to_yiq(*(blend_on_white(b[..., k], a2) for k in range(3)))
    dy, di, dq = y1 - y2, i1 - i2, q1 - q2
    return 0.5053 * dy * dy + 0.299 * di * di + 0.1957 * dq * dq


def rms_distance_ratio(img1, img2, mask):
    """model-viewer's rmsDistanceRatio over the pixels where mask is true."""
    mask = np.asarray(mask, dtype=bool)
    count = int(mask.sum())
    if count == 0:
        raise ValueError("the mask selects no pixel: the model is not in view")
    delta = color_delta(img1, img2)[mask]
    return float(np.sqrt(np.sum(delta * delta) / count) / MAX_COLOR_DISTANCE)


def to_decibel(ratio):
    """model-viewer's toDecibel: 10 log10; -inf for identical images."""
    return float("-inf") if ratio <= 0.0 else 10.0 * float(np.log10(ratio))


def fidelity_db(img1, img2, mask):
    return to_decibel(rms_distance_ratio(img1, img2, mask))


def passes(db):
    return db <= PASS_DB


def srgb8(linear):
    """Linear RGB to 8-bit sRGB: clamp to [0, 1], the sRGB OETF, round to nearest."""
    c = np.clip(np.nan_to_num(np.asarray(linear, dtype=np.float64), nan=0.0), 0.0, 1.0)
    s = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1.0 / 2.4) - 0.055)
    return np.floor(s * 255.0 + 0.5).astype(np.uint8)


def opaque_rgba(rgb8):
    rgb8 = np.asarray(rgb8, dtype=np.uint8)
    alpha = np.full(rgb8.shape[:-1] + (1,), 255, dtype=np.uint8)
    return np.concatenate([rgb8, alpha], axis=-1)


def difference_image(img1, img2, mask, gain=4.0):
    """The delta as a picture on one scale for every case: white where equal, red by
    gain * sqrt(delta / 35215) (a colour distance, full red from a quarter of the largest);
    outside the mask a light grey. (model-viewer's own picture scales by the image's
    largest delta instead, which a single stray bright sample then sets.)"""
    delta = np.where(mask, color_delta(img1, img2), 0.0)
    k = np.round(255.0 * np.minimum(1.0, gain * np.sqrt(delta / MAX_COLOR_DISTANCE)))
    out = np.empty(delta.shape + (3,), dtype=np.uint8)
    out[..., 0] = 255
    out[..., 1] = out[..., 2] = (255 - k).astype(np.uint8)
    out[~np.asarray(mask, dtype=bool)] = 200
    return out


# --- OpenEXR (scanline) -------------------------------------------------------------------

_EXR_TYPES = {0: (np.dtype("<u4"), 4), 1: (np.dtype("<f2"), 2), 2: (np.dtype("<f4"), 4)}
_EXR_LINES = {0: 1, 2: 1, 3: 16}  # compression: scanlines per chunk (NONE, ZIPS, ZIP)


def _exr_attributes(data, path):
    pos, attrs = 8, {}
    while data[pos] != 0:
        end = data.index(b"\0", pos)
        name = data[pos:end].decode()
        end2 = data.index(b"\0", end + 1)
        kind = data[end + 1:end2].decode()
        (size,) = struct.unpack_from("<i", data, end2 + 1)
        attrs[name] = (kind, data[end2 + 5:end2 + 5 + size])
        pos = end2 + 5 + size
    for need in ("channels", "compression", "dataWindow"):
        if need not in attrs:
            raise FidelityError(path, f"EXR header lacks {need}")
    return attrs, pos + 1


def _exr_channels(raw):
    channels, pos = [], 0
    while raw[pos] != 0:
        end = raw.index(b"\0", pos)
        (pixel_type,) = struct.unpack_from("<i", raw, end + 1)
        channels.append((raw[pos:end].decode(), pixel_type))
        pos = end + 17  # type, pLinear + 3 reserved, xSampling, ySampling
    return channels


def _exr_unzip(chunk, raw_size):
    """OpenEXR's ZIP(S) chunk: zlib, then undo the byte predictor and the split halves."""
    if len(chunk) == raw_size:  # stored uncompressed: compression did not pay
        return chunk
    d = np.frombuffer(zlib.decompress(chunk), dtype=np.uint8).astype(np.int64)
    d[1:] -= 128  # the predictor: t[i] = t[i-1] + d[i] - 128 (mod 256), t[0] = d[0]
    t = (np.cumsum(d) & 0xFF).astype(np.uint8)
    half = (len(t) + 1) // 2
    out = np.empty_like(t)
    out[0::2], out[1::2] = t[:half], t[half:]
    return out.tobytes()


def read_exr(path):
    """A scanline EXR as {channel name: float32 array (height, width)}, top row first."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"\x76\x2f\x31\x01":
        raise FidelityError(path, "not an OpenEXR file")
    if data[5] & 0x02 or data[5] & 0x10:
        raise FidelityError(path, "tiled or deep EXR files are not read here")
    attrs, pos = _exr_attributes(data, path)
    compression = attrs["compression"][1][0]
    if compression not in _EXR_LINES:
        raise FidelityError(path, f"EXR compression {compression} is not read here (none, ZIPS, ZIP are)")
    x0, y0, x1, y1 = struct.unpack("<4i", attrs["dataWindow"][1])
    width, height = x1 - x0 + 1, y1 - y0 + 1
    channels = sorted(_exr_channels(attrs["channels"][1]))
    lines = _EXR_LINES[compression]
    chunks = (height + lines - 1) // lines
    offsets = struct.unpack_from(f"<{chunks}Q", data, pos)
    planes = {name: np.zeros((height, width), dtype=np.float32) for name, _ in channels}
    for off in offsets:
        y, size = struct.unpack_from("<ii", data, off)
        n = min(lines, y1 - y + 1)
        raw_size = n * width * sum(_EXR_TYPES[t][1] for _, t in channels)
        block = data[off + 8:off + 8 + size]
        block = block if compression == 0 else _exr_unzip(block, raw_size)
        _exr_scatter(block, channels, planes, y - y0, n, width)
    return planes


def _exr_scatter(block, channels, planes, row, n, width):
    pos = 0
    for line in range(n):
        for name, pixel_type in channels:
            dtype, size = _EXR_TYPES[pixel_type]
            values = np.frombuffer(block, dtype=dtype, count=width, offset=pos)
            planes[name][row + line] = values.astype(np.float32)
            pos += width * size


def exr_layer(planes, path, prefixes, channels="RGB"):
    """The first layer among prefixes ("" for the unnamed one) with every channel."""
    for prefix in prefixes:
        names = [prefix + c for c in channels]
        if all(n in planes for n in names):
            return np.stack([planes[n] for n in names], axis=-1)
    raise FidelityError(path, f"no channels {channels} in layers {prefixes} (has {sorted(planes)})")


# --- PNG and Radiance HDR writers ---------------------------------------------------------


def _png_chunk(kind, payload):
    return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload))


def write_png(path, pixels):
    """8-bit RGB (h, w, 3) or RGBA (h, w, 4) to PNG."""
    pixels = np.ascontiguousarray(pixels, dtype=np.uint8)
    height, width, comps = pixels.shape
    colour_type = {3: 2, 4: 6}[comps]
    rows = np.concatenate([np.zeros((height, 1), dtype=np.uint8), pixels.reshape(height, width * comps)], axis=1)
    body = _png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0))
    body += _png_chunk(b"IDAT", zlib.compress(rows.tobytes(), 9)) + _png_chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + body)


def read_png(path):
    """The PNGs write_png writes (8-bit RGB or RGBA, filter 0 on every row) back."""
    with open(path, "rb") as f:
        data = f.read()
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (size,) = struct.unpack_from(">I", data, pos)
        kind, payload = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + size]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", payload)
        elif kind == b"IDAT":
            idat += payload
        pos += 12 + size
    width, height, _, colour_type = header[:4]
    comps = {2: 3, 6: 4}[colour_type]
    rows = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(height, 1 + width * comps)
    if rows[:, 0].any():
        raise FidelityError(path, "PNG rows with filters other than none are not read here")
    return rows[:, 1:].reshape(height, width, comps)


def write_hdr(path, rgb):
    """Linear float RGB (h, w, 3) to a Radiance .hdr of flat (uncompressed) RGBE scanlines."""
    rgb = np.maximum(np.asarray(rgb, dtype=np.float64), 0.0)
    height, width, _ = rgb.shape
    peak = rgb.max(axis=-1)
    mantissa, exponent = np.frexp(peak)
    scale = np.where(peak > 1e-32, mantissa * 256.0 / np.where(peak > 0, peak, 1.0), 0.0)
    rgbe = np.zeros((height, width, 4), dtype=np.uint8)
    rgbe[..., :3] = np.clip(np.floor(rgb * scale[..., None]), 0, 255).astype(np.uint8)
    rgbe[..., 3] = np.where(peak > 1e-32, exponent + 128, 0).astype(np.uint8)
    head = f"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {height} +X {width}\n".encode()
    with open(path, "wb") as f:
        f.write(head + rgbe.tobytes())
