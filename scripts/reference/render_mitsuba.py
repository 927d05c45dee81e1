"""Renders a Mitsuba 3 scene (as scripts/reference/mitsuba-scene.ts writes it) to a linear image.

    /work/venv-ref/bin/python scripts/reference/render_mitsuba.py SCENE.xml OUT.pfm \
        --spp 4096 --chunk 64 --threads 1

The image is rendered in chunks of `--chunk` samples per pixel, each with its own seed, and their
mean is written after every chunk (atomically), so a long render can be stopped and still leaves
a whole, converged-so-far image; OUT.json beside it says how many samples it holds and how long
they took. `--bench` renders once, at `--spp`, and prints one JSON line of timings instead.

The image is a PFM (Portable Float Map): "PF", width and height, -1.0 (little-endian), then RGB
float32 rows from the bottom row up, as the format has them.
"""

import argparse
import json
import os
import sys
import time


def write_pfm(path, image):
    import numpy as np

    height, width, _ = image.shape
    rows = np.ascontiguousarray(image[::-1].astype('<f4'))
    temporary = path + '.part'
    with open(temporary, 'wb') as out:
        out.write(f'PF\n{width} {height}\n-1.0\n'.encode('ascii'))
        out.write(rows.tobytes())
    os.replace(temporary, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('scene')
    parser.add_argument('output', nargs='?')
    parser.add_argument('--spp', type=int, default=4096, help='samples per pixel in all')
    parser.add_argument('--chunk', type=int, default=64, help='samples per pixel per chunk (its own seed)')
    parser.add_argument('--threads', type=int, default=1)
    parser.add_argument('--bench', action='store_true', help='one render at --spp; print timings as JSON')
    args = parser.parse_args()

    import drjit as dr
    import mitsuba as mi
    import numpy as np

    mi.set_variant('scalar_rgb')
    dr.set_thread_count(args.threads)

    loading = time.perf_counter()
    scene = mi.load_file(args.scene, spp=args.spp)
    loaded = time.perf_counter()

    if args.bench:
        started = time.perf_counter()
        image = mi.render(scene, spp=args.spp, seed=0)
        seconds = time.perf_counter() - started
        pixels = int(image.shape[0]) * int(image.shape[1])
        print(json.dumps({
            'mitsuba': mi.__version__, 'variant': mi.variant(), 'threads': dr.thread_count(),
            'spp': args.spp, 'pixels': pixels, 'seconds_load': loaded - loading, 'seconds_render': seconds,
            'samples_per_second': pixels * args.spp / seconds,
        }))
        return 0

    if not args.output:
        parser.error('OUT.pfm is needed unless --bench')
    chunks = max(1, args.spp // args.chunk)
    total = None
    rendering = 0.0
    for chunk in range(chunks):
        started = time.perf_counter()
        image = np.array(mi.render(scene, spp=args.chunk, seed=chunk), dtype=np.float64)
        rendering += time.perf_counter() - started
        total = image if total is None else total + image
        done = chunk + 1
        write_pfm(args.output, total / done)
        meta = {
            'scene': os.path.basename(args.scene), 'mitsuba': mi.__version__, 'variant': mi.variant(),
            'threads': dr.thread_count(), 'spp': done * args.chunk, 'chunk': args.chunk, 'seeds': f'0..{chunk}',
            'seconds_render': round(rendering, 1),
        }
        with open(args.output + '.json.part', 'w') as out:
            json.dump(meta, out, indent=2)
        os.replace(args.output + '.json.part', os.path.splitext(args.output)[0] + '.json')
        print(f'{done * args.chunk} spp, {rendering:.0f} s', file=sys.stderr, flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
