# A PNG reader for the tests (no imaging library needed): non-interlaced, grey, grey+alpha, RGB
# or RGBA, 8 or 16 bits per channel. Used by tests/volume/povray_compare.py and the FreeCAD
# plugin's test (plugins/freecad/tests/freecad_plugin_test.py).
import struct
import zlib


def read_png(path):
    """(width, height, rows): rows[y][x] is the pixel's tuple of channel values, 0..255 (the
    high byte of 16-bit channels)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + ": not a PNG file")
    i, idat, header = 8, b"", None
    while i < len(data):
        n = struct.unpack(">I", data[i:i + 4])[0]
        kind, chunk = data[i + 4:i + 8], data[i + 8:i + 8 + n]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", chunk[:13])
        elif kind == b"IDAT":
            idat += chunk
        i += 12 + n
    w, h, depth, colour, _, _, interlace = header
    if depth not in (8, 16) or interlace != 0 or colour not in (0, 2, 4, 6):
        raise ValueError(path + ": only non-interlaced 8/16-bit grey or RGB(A) PNG is read here")
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour]
    step = depth // 8
    bpp = channels * step
    raw, stride, prev, rows = zlib.decompress(idat), w * bpp, bytearray(w * bpp), []
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        # Undo the row's filter (PNG specification, section 9).
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[k * bpp + ch * step] for ch in range(channels)) for k in range(w)])
        prev = line
    return w, h, rows
