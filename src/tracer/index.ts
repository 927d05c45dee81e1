/**
 * The tracer: packed scene → traced tiles → assembled image. Knows rays, nothing of the DOM,
 * workers or text.
 */
export { packScene, repackScene, sizedSceneOf, type PackOptions, type PackedRevision, type RepackedScene, type SceneAllocator } from './pack.ts';
export { ESTIMATED_REFINED_SHARE, drawnItemCount, imageSize, refineSampleWeight, refinesEdges, renderCostFacts, sampleBufferSize, supersampling, type PackedScene, type RenderCostFacts } from './packed-scene.ts';
export { PASS_SIZES, REFINE_PASS, TILE_SAMPLES, forEachSample, passSize, planTiles, sampleCount, tracedInPass, type Tile } from './passes.ts';
export { samplingSetup, type SamplingSetup } from './sampling.ts';
export { SAMPLE_BYTES, type RayCounts, type TileTracer } from './tile-tracer.ts';
export { pickedSample, probeItem } from './pick.ts';
export { NO_ID_YET, PixelItemIds } from './item-ids.ts';
export { KernelProbe, type Probe, type Ray } from './kernel/probe.ts';
export { SampleImage, displayRegion, resolvePixels } from './image.ts';
export { renderSamples } from './render-scene.ts';
export { TRACE_ENGINES, createTileTracer, defaultEngine, engineAvailable, isTraceEngine, packForWorkers, repackForWorkers, type TraceEngine } from './engine.ts';
export { isSharedScene, packSharedScene, repackSharedScene, sharedScenesAvailable, type SharedPackedScene } from './kernel/kernel.ts';
