/**
 * The bound scene: where its sections lie in linear memory, and the header values every ray
 * reads, copied into globals once per scene by `bind`. Field reads of items, lights and nodes go
 * through the `@inline` loads below, which compile to a single `f64.load offset=…`.
 *
 * AssemblyScript, compiled to WebAssembly by `npm run build:kernel`. It reads the layout that
 * `src/tracer/layout.ts` defines, imported from that very file.
 */

import { HEADER_FIELDS, Header, ITEM_STRIDE, IntegratorTag, LIGHT_STRIDE, MAX_BVH_DEPTH, MAX_MESH_DEPTH, MEDIUM_STACK_DEPTH, MESH_NODE_BLOCKS, MESH_NODE_WIDTH, MESH_STRIDE, NODE_STRIDE, PAIR_STRIDE, REFINE_TILE_SIDE, SamplingTag, TEXTURE_STRIDE } from '../../layout';

export const ITEM_BYTES: usize = ITEM_STRIDE << 3;
export const LIGHT_BYTES: usize = LIGHT_STRIDE << 3;
export const NODE_BYTES: usize = NODE_STRIDE << 3;
export const TEXTURE_BYTES: usize = TEXTURE_STRIDE << 3;
export const PAIR_BYTES: usize = PAIR_STRIDE << 3;
export const MESH_BYTES: usize = MESH_STRIDE << 3;
/** Bytes of the scene hierarchy walk's stack, the start of a worker's scratch area. */
export const STACK_BYTES: usize = MAX_BVH_DEPTH * 2 * 4;
/**
 * Bytes of a mesh entry on a mesh hierarchy walk's stack: a slot's child and count (i32 each) and
 * the distance its box is entered at (f32), and a word to keep entries 16 bytes.
 */
export const MESH_ENTRY_BYTES: usize = 16;
/** Bytes of a mesh node's enter distances (an f32 per slot of its blocks), kept while its entered slots go onto the stack. */
export const MESH_ENTERS_BYTES: usize = MESH_NODE_BLOCKS * MESH_NODE_WIDTH * 4;
/**
 * Bytes of a mesh walk's per-ray slab terms (`meshes.ts`), before its stack: nine f32x4 (the
 * origin rounded for the near and the far planes, and the reciprocal direction, each axis's
 * splat to four lanes), which the node tests load rather than make anew at every node.
 */
export const MESH_RAY_BYTES: usize = 9 * 16;
/**
 * Bytes of a mesh hierarchy walk's scratch (walked inside a leaf of the scene's): its per-ray
 * slab terms, the node's enter distances, then its stack: all but one slot of a node a level, and the root.
 */
export const MESH_STACK_BYTES: usize = MESH_RAY_BYTES + MESH_ENTERS_BYTES + ((MESH_NODE_BLOCKS * MESH_NODE_WIDTH - 1) * MAX_MESH_DEPTH + 1) * MESH_ENTRY_BYTES;
/** Bytes of the medium stack that follows it: an item address (u32) per refracting item a ray is inside. */
export const MEDIUM_BYTES: usize = MEDIUM_STACK_DEPTH * 4;
/** Bytes of the refine pass's centre colours: a tile and its one-sample border, RGB. */
export const CENTRES_BYTES: usize = (REFINE_TILE_SIDE + 2) * (REFINE_TILE_SIDE + 2) * 3;

// Section addresses.
export let items: usize = 0;
export let lights: usize = 0;
export let nodes: usize = 0;
export let leaves: usize = 0;
export let unbounded: usize = 0;
export let pairs: usize = 0;
export let unpaired: usize = 0;
export let textures: usize = 0;
export let lattice: usize = 0;
export let texels: usize = 0;
export let meshes: usize = 0;
/** The mesh data section, which the mesh records' offsets count into. */
export let meshData: usize = 0;
// Counts.
export let itemCount: i32 = 0;
export let lightCount: i32 = 0;
export let nodeCount: i32 = 0;
export let unboundedCount: i32 = 0;
export let pairCount: i32 = 0;
export let unpairedCount: i32 = 0;
// The image, the camera and the integrator's settings.
export let bufferWidth: f64 = 0;
export let bufferHeight: f64 = 0;
export let distscreen: f64 = 0;
export let maxBounces: i32 = 0;
/** The most secondary rays a camera ray's tree may hold. */
export let rayTreeLimit: i32 = 0;
export let ambientR: f64 = 0;
export let ambientG: f64 = 0;
export let ambientB: f64 = 0;
export let header: usize = 0;
export let seed: i32 = 0;
// Sampling, as the packer derived it (`samplingFacts` of `src/tracer/pack/sampling-facts.ts`).
/** k: rays per sample along each axis. */
export let samplingGrid: i32 = 1;
/** Where the rays of passes 32…1 go: `SamplingSetup.passTag` (adaptive's centre ray is `Middle`). */
export let passSampling: i32 = SamplingTag.Corner;
/** Rays each sample of passes 32…1 traces. */
export let raysPerSample: i32 = 1;
/** Buffer samples per pixel along each axis: the camera's scale. */
export let bufferScale: f64 = 1;
export let samplingThreshold: f64 = 0;
// The path integrator's settings (a Whitted scene leaves them at their defaults, unread).
/** An `IntegratorTag`. */
export let integrator: i32 = IntegratorTag.Whitted;
/** `bounces`: the most scattering events on a path. */
export let pathBounces: i32 = 0;
/** The uniform environment's linear radiance. */
export let skyR: f64 = 0;
export let skyG: f64 = 0;
export let skyB: f64 = 0;
/** The thin lens: its radius (0: a pinhole) and its focus distance along the view axis. */
/** 2^`exposure`: each path sample's radiance is scaled by it before it is rounded and summed. */
export let exposureScale: f64 = 1;
export let lensRadius: f64 = 0;
export let focusDistance: f64 = 0;
// This worker's scratch: the BVH stack (i32 node indices), a mesh hierarchy's stack (walked
// inside a leaf of the scene's), the medium stack, the refine pass's centre colours, then one
// last-blocker per light.
export let bvhStack: usize = 0;
export let meshStack: usize = 0;
export let mediumStack: usize = 0;
export let centres: usize = 0;
export let lastBlocker: usize = 0;

/**
 * The path integrator's scratch, laid out by `bindPath` (`emitters.ts`) after the scene's: the
 * linear value of each sRGB byte (256 f64), then the sampled emitters' records.
 */
export let srgbTable: usize = 0;

/** The linear value of the sRGB-encoded byte `encoded` (a texel's channel), from the table `bindPath` fills. */
// @ts-ignore: decorator
@inline export function srgbDecoded(encoded: u8): f64 {
  return load<f64>(srgbTable + (<usize>encoded << 3));
}

/** Reads field `field` of the record at `record`. */
// @ts-ignore: decorator
@inline export function f64At(record: usize, field: i32): f64 {
  return load<f64>(record + (<usize>field << 3));
}

/**
 * JavaScript's ToInt32, as `x | 0` gives it: truncated, then modulo 2³² (not saturated), and 0
 * for NaN and ±Infinity. Below 2³¹ a 32-bit truncation is it; above, the remainder of the
 * truncated value by 2³² is taken in doubles, which is exact (both terms are integers, multiples
 * of a power of two that their difference, below 2³², is a multiple of too). No 64-bit integers:
 * wasm2js (the `js` engine) cannot lower a saturating 64-bit truncation.
 */
// @ts-ignore: decorator
@inline export function toInt32(x: f64): i32 {
  if (Math.abs(x) < 2147483648) return <i32>x;
  if (!isFinite(x)) return 0;
  const whole = Math.trunc(x);
  return <i32>(<u32>(whole - 4294967296 * Math.floor(whole / 4294967296)));
}

/**
 * Binds the scene at `scene` and the scratch area at `scratch` (`scratchBytes` of them,
 * owned by the calling worker alone). The path integrator's part of the scratch, which follows,
 * is bound by `bindPath` (`emitters.ts`).
 */
export function bindScene(scene: usize, scratch: usize): void {
  header = scene;
  const h = scene;
  items = scene + <usize>f64At(h, Header.ItemsAt);
  lights = scene + <usize>f64At(h, Header.LightsAt);
  nodes = scene + <usize>f64At(h, Header.NodesAt);
  leaves = scene + <usize>f64At(h, Header.LeavesAt);
  unbounded = scene + <usize>f64At(h, Header.UnboundedAt);
  pairs = scene + <usize>f64At(h, Header.PairsAt);
  unpaired = scene + <usize>f64At(h, Header.UnpairedAt);
  textures = scene + <usize>f64At(h, Header.TexturesAt);
  lattice = scene + <usize>f64At(h, Header.LatticeAt);
  texels = scene + <usize>f64At(h, Header.TexelsAt);
  meshes = scene + <usize>f64At(h, Header.MeshesAt);
  meshData = scene + <usize>f64At(h, Header.MeshDataAt);
  itemCount = <i32>f64At(h, Header.ItemCount);
  lightCount = <i32>f64At(h, Header.LightCount);
  nodeCount = <i32>f64At(h, Header.NodeCount);
  unboundedCount = <i32>f64At(h, Header.UnboundedCount);
  pairCount = <i32>f64At(h, Header.PairCount);
  unpairedCount = <i32>f64At(h, Header.UnpairedCount);
  bufferWidth = f64At(h, Header.BufferWidth);
  bufferHeight = f64At(h, Header.BufferHeight);
  distscreen = f64At(h, Header.Distscreen);
  maxBounces = <i32>f64At(h, Header.MaxBounces);
  rayTreeLimit = <i32>f64At(h, Header.RayTreeLimit);
  ambientR = f64At(h, Header.Ambient);
  ambientG = f64At(h, Header.Ambient + 1);
  ambientB = f64At(h, Header.Ambient + 2);
  seed = toInt32(f64At(h, Header.Seed));
  samplingGrid = <i32>f64At(h, Header.SamplingGrid);
  passSampling = <i32>f64At(h, Header.PassSampling);
  raysPerSample = <i32>f64At(h, Header.RaysPerSample);
  bufferScale = f64At(h, Header.BufferScale);
  samplingThreshold = f64At(h, Header.SamplingThreshold);
  integrator = <i32>f64At(h, Header.Integrator);
  pathBounces = <i32>f64At(h, Header.PathBounces);
  skyR = f64At(h, Header.Sky);
  skyG = f64At(h, Header.Sky + 1);
  skyB = f64At(h, Header.Sky + 2);
  exposureScale = f64At(h, Header.ExposureScale);
  lensRadius = f64At(h, Header.LensRadius);
  focusDistance = f64At(h, Header.FocusDistance);
  bvhStack = scratch;
  meshStack = scratch + STACK_BYTES;
  mediumStack = meshStack + MESH_STACK_BYTES;
  centres = mediumStack + MEDIUM_BYTES;
  lastBlocker = centres + CENTRES_BYTES;
  for (let i = 0; i < lightCount; i++) store<usize>(lastBlocker + (<usize>i << 2), 0);
}

/** Bytes of the scratch `bindScene` lays out for a scene of `lights` lights, the part every integrator reads. */
export function sceneScratchBytes(lights: i32): usize {
  return STACK_BYTES + MESH_STACK_BYTES + MEDIUM_BYTES + CENTRES_BYTES + (<usize>lights << 2);
}

/** Numbers in the header, for a host's check that it and the kernel agree on the layout. */
export function headerFields(): i32 {
  return HEADER_FIELDS;
}

/**
 * Where the kernel's static data ends (the tables of the standard library's `Math.pow`, which
 * the sRGB curve uses), for a host's check that the scene it places at its `SCENE_AT` lies past it:
 * instantiating a module writes that data into the memory it imports.
 */
export function staticDataEnd(): usize {
  return __heap_base;
}
