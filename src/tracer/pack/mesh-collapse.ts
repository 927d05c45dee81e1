/**
 * Collapses the build's four-wide tree (`mesh-bvh.ts`: nodes of one block, `MeshNodeField`) into
 * nodes of up to `MESH_NODE_BLOCKS` blocks: a node takes in its children's slots in place of their
 * own, the child of the largest box first, while its slots fit. A ray's walk is one chain of
 * dependent reads, a node per level (a terrain's camera ray visits about nine four-wide nodes and
 * one leaf), so a node of several blocks, whose loads go out together, shortens the chain.
 *
 * The slots keep their boxes (the very f32 ones, rounded outward, that the four-wide tree had) and
 * leaves their ranges of the leaf-ordered triangles, so every ray tests the same triangles' hits
 * against the same numbering and keeps the same one: the collapse changes no image. A node never
 * takes more blocks than the source nodes it merges, so the bytes do not grow.
 */

import { MAX_MESH_DEPTH, MESH_NODE_BLOCKS, MESH_NODE_BYTES, MESH_NODE_WIDTH, MeshNodeField } from '../layout.ts';

// The layout's numbers as local constants (see mesh-bvh.ts).
const WORDS = MESH_NODE_BYTES / 4;
const WIDTH = MESH_NODE_WIDTH;
const MOST_SLOTS = MESH_NODE_WIDTH * MESH_NODE_BLOCKS;
const MIN_X = MeshNodeField.MinX, MIN_Y = MeshNodeField.MinY, MIN_Z = MeshNodeField.MinZ;
const MAX_X = MeshNodeField.MaxX, MAX_Y = MeshNodeField.MaxY, MAX_Z = MeshNodeField.MaxZ;
const CHILD = MeshNodeField.Child, COUNT = MeshNodeField.Count;

/** One collapse's state: the source tree, the nodes written so far, and per level the slots of the node being made. */
class Collapse {
  readonly outWords: Int32Array<ArrayBuffer>;
  readonly outFloats: Float32Array;
  blocks = 0;
  /** The blocks of the node `collapseNode` made last. */
  madeBlocks = 0;
  /** Per level: each slot's source, as its block and its lane there. */
  readonly slotBlock = new Int32Array((MAX_MESH_DEPTH + 1) * MOST_SLOTS);
  readonly slotLane = new Int32Array((MAX_MESH_DEPTH + 1) * MOST_SLOTS);
  /** Per level: each slot's child's filled slots and the half area of its box if it is inner (else 0 and 0). */
  readonly slotTakes = new Int32Array((MAX_MESH_DEPTH + 1) * MOST_SLOTS);
  readonly slotArea = new Float64Array((MAX_MESH_DEPTH + 1) * MOST_SLOTS);
  /** Per level: each slot's `Child` and `Count` in the collapsed tree. */
  readonly slotChild = new Int32Array((MAX_MESH_DEPTH + 1) * MOST_SLOTS);
  readonly slotCount = new Int32Array((MAX_MESH_DEPTH + 1) * MOST_SLOTS);

  constructor(readonly words: Int32Array, readonly floats: Float32Array, sourceBlocks: number) {
    this.outWords = new Int32Array(sourceBlocks * WORDS);
    this.outFloats = new Float32Array(this.outWords.buffer);
  }
}

/**
 * The tree of `blocks` one-block nodes in `words` (and `floats`, the same buffer), root at 0,
 * collapsed: its nodes (`MESH_NODE_BYTES` a block), their blocks, and the root's.
 */
export function collapseTree(words: Int32Array, floats: Float32Array, blocks: number): { nodes: ArrayBuffer; blocks: number; rootBlocks: number } {
  const c = new Collapse(words, floats, blocks);
  collapseNode(c, 0, 0);
  return { nodes: c.outWords.buffer.slice(0, c.blocks * MESH_NODE_BYTES), blocks: c.blocks, rootBlocks: c.madeBlocks };
}

/** Writes an empty slot at word `o` (a block's start plus its lane): an inverted box, which every ray misses, and no child. */
export function writeEmptySlot(words: Int32Array, floats: Float32Array, o: number): void {
  floats[o + MIN_X] = floats[o + MIN_Y] = floats[o + MIN_Z] = Infinity;
  floats[o + MAX_X] = floats[o + MAX_Y] = floats[o + MAX_Z] = -Infinity;
  words[o + CHILD] = 0;
  words[o + COUNT] = 0;
}

/** The filled slots of one-block source node `block` (a cell's leaf of no triangles, between filled ones, is empty). */
function filledSlots(words: Int32Array, block: number): number {
  let slots = 0;
  for (let lane = 0; lane < WIDTH; lane++) if (words[block * WORDS + COUNT + lane] !== 0) slots++;
  return slots;
}

/** Sets the level's slots from `at` on to the filled slots of source node `block`, in order. */
function takeSlots(c: Collapse, block: number, at: number): void {
  const { words, floats, slotBlock, slotLane, slotTakes, slotArea } = c;
  for (let lane = 0; lane < WIDTH; lane++) {
    const w = block * WORDS + lane;
    const count = words[w + COUNT];
    if (count === 0) continue;
    slotBlock[at] = block;
    slotLane[at] = lane;
    // Only an inner slot is ever taken in, so only its children and area are asked for.
    slotTakes[at] = count < 0 ? filledSlots(words, words[w + CHILD]) : 0;
    slotArea[at++] = count < 0 ? slotHalfArea(floats, block, lane) : 0;
  }
}

/** Half the surface area of slot `lane` of source block `block`. */
function slotHalfArea(floats: Float32Array, block: number, lane: number): number {
  const w = block * WORDS + lane;
  const x = floats[w + MAX_X] - floats[w + MIN_X], y = floats[w + MAX_Y] - floats[w + MIN_Y], z = floats[w + MAX_Z] - floats[w + MIN_Z];
  return x * y + y * z + z * x;
}

/** Writes the collapse of source node `source`, made at level `level`, returning its first block (its blocks in `madeBlocks`). */
function collapseNode(c: Collapse, source: number, level: number): number {
  const { words, floats, slotBlock, slotLane, slotTakes, slotArea, slotChild, slotCount } = c;
  const at = level * MOST_SLOTS;
  let slots = filledSlots(words, source);
  takeSlots(c, source, at);
  // Take in the inner slot of the largest box whose children still fit, until none does.
  while (true) {
    let widest = -1;
    let widestArea = -1;
    for (let k = 0; k < slots; k++) {
      const takes = slotTakes[at + k];
      if (takes === 0 || slots - 1 + takes > MOST_SLOTS) continue;
      const area = slotArea[at + k];
      if (area > widestArea) {
        widestArea = area;
        widest = k;
      }
    }
    if (widest < 0) break;
    const child = words[slotBlock[at + widest] * WORDS + slotLane[at + widest] + CHILD];
    const taken = slotTakes[at + widest];
    for (let k = slots - 1; k > widest; k--) {
      slotBlock[at + k + taken - 1] = slotBlock[at + k];
      slotLane[at + k + taken - 1] = slotLane[at + k];
      slotTakes[at + k + taken - 1] = slotTakes[at + k];
      slotArea[at + k + taken - 1] = slotArea[at + k];
    }
    takeSlots(c, child, at + widest);
    slots += taken - 1;
  }
  const blocks = Math.ceil(slots / WIDTH);
  const node = c.blocks;
  c.blocks += blocks;
  for (let k = 0; k < slots; k++) {
    const w = slotBlock[at + k] * WORDS + slotLane[at + k];
    if (words[w + COUNT] < 0) {
      slotChild[at + k] = collapseNode(c, words[w + CHILD], level + 1);
      slotCount[at + k] = -c.madeBlocks;
    } else {
      slotChild[at + k] = words[w + CHILD];
      slotCount[at + k] = words[w + COUNT];
    }
  }
  const { outWords, outFloats } = c;
  for (let k = 0; k < blocks * WIDTH; k++) {
    const o = (node + ((k / WIDTH) | 0)) * WORDS + (k % WIDTH);
    if (k >= slots) {
      writeEmptySlot(outWords, outFloats, o);
      continue;
    }
    const w = slotBlock[at + k] * WORDS + slotLane[at + k];
    outFloats[o + MIN_X] = floats[w + MIN_X];
    outFloats[o + MIN_Y] = floats[w + MIN_Y];
    outFloats[o + MIN_Z] = floats[w + MIN_Z];
    outFloats[o + MAX_X] = floats[w + MAX_X];
    outFloats[o + MAX_Y] = floats[w + MAX_Y];
    outFloats[o + MAX_Z] = floats[w + MAX_Z];
    outWords[o + CHILD] = slotChild[at + k];
    outWords[o + COUNT] = slotCount[at + k];
  }
  c.madeBlocks = blocks;
  return node;
}
