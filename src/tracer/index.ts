/**
 * The tracer: packed scene → traced tiles → assembled image. Knows rays, nothing of the DOM,
 * workers or text.
 */
export { packScene, sizedSceneOf, type PackOptions, type SceneAllocator } from './pack/pack.ts';
export { repackScene, type PackedRevision, type RepackedScene } from './pack/repack.ts';
export { ESTIMATED_REFINED_SHARE, distscreenOf, drawnItemCount, exposureScale, imageSize, isPathTraced, refineSampleWeight, samplesPerPixel, setSamplesPerPixel, refinesEdges, renderCostFacts, sampleBufferSize, supersampling, type PackedScene, type RenderCostFacts } from './pack/packed-scene.ts';
export { ACCUMULATE_PASS, CompletedSamples, PASS_SIZES, PLAN_VERSION, REFINE_PASS, TILE_SAMPLES, accumulationRounds, forEachSample, isPathTile, passSize, planAccumulation, planPathTiles, planTiles, sampleCount, samplesPerTilePixel, tracedInPass, type PathTile, type Tile } from './passes.ts';
export { samplingSetup, type SamplingSetup } from './pack/sampling-facts.ts';
export { SAMPLE_BYTES, type RayCounts, type TileTracer } from './tile-tracer.ts';
export { pickedSample, probeItem, probePixel } from './kernel/pick.ts';
export { NO_ID_YET, PixelItemIds } from './image/item-ids.ts';
export { KernelProbe, KernelRayCaster, type Probe, type Ray } from './kernel/probe.ts';
export { RESOLVE_VERSION, SampleImage, displayRegion, resolvePixels } from './image/sample-image.ts';
export { renderSamples } from './image/render-samples.ts';
export { PathAccumulator, NOISE_DARKEST_LUMINANCE, paintTileResult } from './image/path-accumulator.ts';
export { TRACE_ENGINES, defaultEngine, engineAvailable, isTraceEngine, type TraceEngine } from './kernel/engine.ts';
export { createTileTracer, isSharedScene, packForWorkers, packSharedScene, repackForWorkers, repackSharedScene, sharedScenesAvailable, type SharedPackedScene } from './kernel/kernel.ts';
