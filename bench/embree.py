"""Embree 4, through its Python binding embreex, on the rays `npm run bench -- --mesh --embree` wrote.

    python bench/embree.py DIR [RUNS]

DIR holds what bench/mesh.ts wrote (little-endian): vertices.f32 (x y z per vertex, the mesh's
object space, which is the terrain's world space), triangles.u32 (three vertex indices each),
camera.f32 and shadow.f32 (per ray: origin xyz, unit direction xyz, and the farthest distance that
counts: infinity for a camera ray, the light's distance less the surface offset for a shadow ray).

On one core (the process is pinned to one CPU before Embree starts, so its task scheduler makes
one thread): the scene's build (the first query commits it), then the camera rays as nearest-hit
queries and the shadow rays as occlusion queries, RUNS times: the median (as bench/mesh.ts takes
its own) and the best. Prints one JSON document.
"""

import json
import os
import sys
import time

# One CPU before Embree's task scheduler starts: it sizes its thread pool from the affinity mask.
os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})

try:
    import numpy as np
    from embreex import mesh_construction, rtcore_scene
except ImportError as error:
    print(json.dumps({"error": f"embreex is missing ({error}): pip install embreex numpy"}))
    sys.exit(2)

directory = sys.argv[1]
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5


def read(name, dtype, columns):
    return np.fromfile(os.path.join(directory, name), dtype=dtype).reshape(-1, columns)


vertices = read("vertices.f32", "<f4", 3)
triangles = read("triangles.u32", "<u4", 3).astype(np.int32)
camera = read("camera.f32", "<f4", 7)
shadow = read("shadow.f32", "<f4", 7)


def build():
    scene = rtcore_scene.EmbreeScene()
    mesh_construction.TriangleMesh(scene, vertices, triangles)
    started = time.perf_counter()
    # embreex commits the scene at its first query: one ray, whose own cost is lost in the build's.
    scene.run(camera[:1, 0:3].copy(), camera[:1, 3:6].copy())
    return scene, (time.perf_counter() - started) * 1000


builds = []
scene = None
for _ in range(max(1, runs // 2)):
    scene, ms = build()
    builds.append(ms)

origins, directions = np.ascontiguousarray(camera[:, 0:3]), np.ascontiguousarray(camera[:, 3:6])
shadow_origins, shadow_directions = np.ascontiguousarray(shadow[:, 0:3]), np.ascontiguousarray(shadow[:, 3:6])
shadow_far = np.ascontiguousarray(shadow[:, 6])
camera_ms, shadow_ms, cpu_ms = [], [], []
for _ in range(runs):
    cpu = time.process_time()
    started = time.perf_counter()
    hits = scene.run(origins, directions)
    camera_ms.append((time.perf_counter() - started) * 1000)
    started = time.perf_counter()
    blocked = scene.run(shadow_origins, shadow_directions, dists=shadow_far, query="OCCLUDED")
    shadow_ms.append((time.perf_counter() - started) * 1000)
    # The process's CPU time too: on a machine shared with other work, wall time counts the waits.
    cpu_ms.append((time.process_time() - cpu) * 1000)

totals = sorted(c + s for c, s in zip(camera_ms, shadow_ms))
# The upper middle of an even count, as bench/median.ts takes it.
median = totals[len(totals) // 2]
rays = len(camera) + len(shadow)
print(
    json.dumps(
        {
            "embree": "embreex " + getattr(sys.modules.get("embreex"), "__version__", ""),
            "threads": 1,
            "triangles": len(triangles),
            "buildMs": min(builds),
            "cameraRays": len(camera),
            "shadowRays": len(shadow),
            "cameraHits": int(np.count_nonzero(hits >= 0)),
            "shadowBlocked": int(np.count_nonzero(blocked >= 0)),
            "cameraMs": sorted(camera_ms)[len(camera_ms) // 2],
            "shadowMs": sorted(shadow_ms)[len(shadow_ms) // 2],
            "ms": median,
            "bestMs": totals[0],
            "cpuMs": sorted(cpu_ms)[len(cpu_ms) // 2],
            "mraysPerSecond": rays / median / 1000,
        }
    )
)
