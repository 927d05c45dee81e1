/**
 * Renders one scene file with the CLI engine and prints one JSON line of measurements. Run in a
 * child process per scene by bench/run.ts, so that peak memory is the scene's own. Worker start-up
 * (about a quarter second: each thread loads the TypeScript sources) is measured apart, and the
 * scene is rendered twice: `msTotalCold` is the first render, the other figures the second.
 */

import { drawnItemCount, imageSize } from '../src/tracer/index.ts';
import { loadSceneFile, loadSceneText } from '../src/node/load-scene.ts';
import { createNodePool } from '../src/node/node-pool.ts';
import { renderOnPool } from '../src/node/render-file.ts';

const [file, workersText] = process.argv.slice(2);
const workers = Number(workersText);
const loadStarted = performance.now();
const loaded = await loadSceneFile(file);
if (!loaded.packed) {
  console.log(JSON.stringify({ file, error: loaded.diagnostics.map((d) => `${d.line}:${d.column} ${d.message}`).join('; ') }));
  process.exit(1);
}
const msLoad = performance.now() - loadStarted;
// Memory with the scene loaded and packed, before any worker: what the workers add is the rest.
const rssLoadedMB = Math.round(process.memoryUsage().rss / 1e6);
// Warm the workers first, as the browser's are between renders: the figures are the render's own.
const poolStarted = performance.now();
const pool = createNodePool(workers);
const warmUp = await loadSceneText('global {\n width 64\n height 64\n}\nitem {\n type sphere\n}\n', file);
await renderOnPool(pool, warmUp.packed!);
const msWorkerStart = performance.now() - poolStarted;
// The first render of the scene compiles its code paths in the workers; the second is what the
// app's warm runs are compared with. Both are reported.
const cold = await renderOnPool(pool, loaded.packed);
const result = await renderOnPool(pool, loaded.packed);
pool.close();
const { width, height } = imageSize(loaded.packed);
const rays = result.rays;
const totalRays = rays.camera + rays.shadow + rays.reflected + rays.transmitted;
console.log(
  JSON.stringify({
    file,
    width,
    height,
    samples: result.samples,
    items: drawnItemCount(loaded.packed),
    rays: { ...rays, total: totalRays },
    msLoad: Math.round(msLoad),
    msStages: Object.fromEntries(Object.entries(loaded.ms).map(([stage, ms]) => [stage, Math.round(ms)])),
    packedMB: +(loaded.packed.byteLength / 1e6).toFixed(1),
    rssLoadedMB,
    msWorkerStart: Math.round(msWorkerStart),
    msFirstPass: Math.round(result.msFirstPass),
    msTotal: Math.round(result.msTotal),
    msTotalCold: Math.round(cold.msTotal),
    // Where the warm render's time went: tracing (per worker), painting on the owner thread, and
    // the rest (messages, scheduling, waiting) as what the total leaves over.
    msTracePerWorker: Math.round(result.msTrace / workers),
    msPaint: Math.round(result.msPaint),
    nsPerRay: +((result.msTrace * 1e6) / totalRays).toFixed(1),
    workers,
    mraysPerSecondPerWorker: +(totalRays / result.msTotal / 1000 / workers).toFixed(3),
    peakMB: Math.round(process.resourceUsage().maxRSS / 1024),
  }),
);
