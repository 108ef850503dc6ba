#!/usr/bin/env python3
# Recompresses PNGs written by smf (stored deflate blocks) with zlib level 9, in place, for committing.
#   scripts/compress_png.py a.png [b.png ...]
import sys, zlib, struct
def recompress(path):
    d = open(path,'rb').read(); assert d[:8] == b'\x89PNG\r\n\x1a\n'
    i = 8; chunks = []; idat = b''
    while i < len(d):
        n, = struct.unpack('>I', d[i:i+4]); t = d[i+4:i+8]; body = d[i+8:i+8+n]; i += 12 + n
        if t == b'IDAT': idat += body
        else: chunks.append((t, body))
    raw = zlib.decompress(idat); z = zlib.compress(raw, 9)
    out = b'\x89PNG\r\n\x1a\n'
    for t, body in chunks:
        if t == b'IEND':
            out += struct.pack('>I', len(z)) + b'IDAT' + z + struct.pack('>I', zlib.crc32(b'IDAT' + z) & 0xffffffff)
        out += struct.pack('>I', len(body)) + t + body + struct.pack('>I', zlib.crc32(t + body) & 0xffffffff)
    open(path, 'wb').write(out)
for p in sys.argv[1:]: recompress(p)
