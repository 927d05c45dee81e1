/**
 * Procedurally generates the project's own textures into public/textures/.
 *
 *   npx tsx scripts/make-textures.ts
 *
 * Everything is deterministic: the only randomness is a seeded PRNG (mulberry32),
 * so running the script twice writes byte-identical files.
 *
 * Files written (all 256x256, all tileable so `tex_rep 1` shows no seams):
 *   marble.png   RGB PNG, value-noise turbulence veins
 *   bricks.jpg   JPEG (jpeg-js, quality 85), running-bond brick wall
 *   stencil.png  RGB PNG + tRNS colour key 0,0,0: the pure-black holes are transparent
 *   leaves.png   RGBA PNG, leaves on a fully transparent background
 *   keyed.png    RGB PNG, cheese with exact 00FF00 holes for `tex_cut 1` + `tex_color_cut 00ff00`
 */
import { mkdirSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { crc32 } from "node:zlib";
import { PNG } from "pngjs";
import jpeg from "jpeg-js";
import { seededRandom } from './support/seeded-random.ts';

const OUT_DIR = join(dirname(fileURLToPath(import.meta.url)), "..", "public", "textures");
const SIZE = 256;
const MAX_BYTES = 150 * 1024;

// ---------------------------------------------------------------------------
// Deterministic helpers
// ---------------------------------------------------------------------------


/**
 * Periodic 2D value noise: random values on a `period`×`period` lattice, smoothstep
 * interpolation, wrapping at the lattice edge so the result tiles.
 */
function makeValueNoise(seed: number, period: number): (x: number, y: number) => number {
  const rand = seededRandom(seed);
  const lattice = new Float64Array(period * period);
  for (let i = 0; i < lattice.length; i++) lattice[i] = rand();
  const at = (ix: number, iy: number): number => {
    const x = ((ix % period) + period) % period;
    const y = ((iy % period) + period) % period;
    return lattice[y * period + x]!;
  };
  const smooth = (t: number): number => t * t * (3 - 2 * t);
  return (x, y) => {
    const x0 = Math.floor(x);
    const y0 = Math.floor(y);
    const fx = smooth(x - x0);
    const fy = smooth(y - y0);
    const a = at(x0, y0) + (at(x0 + 1, y0) - at(x0, y0)) * fx;
    const b = at(x0, y0 + 1) + (at(x0 + 1, y0 + 1) - at(x0, y0 + 1)) * fx;
    return a + (b - a) * fy; // in [0, 1]
  };
}

/**
 * Tileable fractal sum over a SIZE×SIZE image: octave i uses a lattice of
 * base·2^i cells across the image, so every octave wraps exactly at the edge.
 * Returns a value in [0, 1].
 */
function makeFbm(seed: number, baseCells: number, octaves: number, persistence: number) {
  const layers: { noise: (x: number, y: number) => number; cells: number; amp: number }[] = [];
  let amp = 1;
  let total = 0;
  for (let i = 0; i < octaves; i++) {
    const cells = baseCells << i;
    layers.push({ noise: makeValueNoise(seed * 131 + i * 7919, cells), cells, amp });
    total += amp;
    amp *= persistence;
  }
  return (px: number, py: number): number => {
    let sum = 0;
    for (const l of layers) sum += l.amp * l.noise((px / SIZE) * l.cells, (py / SIZE) * l.cells);
    return sum / total;
  };
}

const clamp255 = (v: number): number => Math.max(0, Math.min(255, Math.round(v)));
const mix = (a: number, b: number, t: number): number => a + (b - a) * t;

type RGB = readonly [number, number, number];
const mixRGB = (a: RGB, b: RGB, t: number): RGB => [mix(a[0], b[0], t), mix(a[1], b[1], t), mix(a[2], b[2], t)];

/** An RGBA pixel buffer (the layout pngjs and jpeg-js both take). */
function newImage(): Buffer {
  return Buffer.alloc(SIZE * SIZE * 4);
}
function setPixel(data: Buffer, x: number, y: number, c: RGB, alpha = 255): void {
  const i = (y * SIZE + x) * 4;
  data[i] = clamp255(c[0]);
  data[i + 1] = clamp255(c[1]);
  data[i + 2] = clamp255(c[2]);
  data[i + 3] = alpha;
}

function encodePng(data: Buffer, colorType: 2 | 6): Buffer {
  const png = new PNG({ width: SIZE, height: SIZE });
  data.copy(png.data);
  // colorType 2 drops the (ignored) alpha bytes of the RGBA input buffer.
  return PNG.sync.write(png, { colorType, inputHasAlpha: true, deflateLevel: 9 });
}

/** Reads the IHDR colour type (byte 25 of a PNG file). */
const pngColorType = (file: Buffer): number => file[25]!;

function write(name: string, bytes: Buffer): void {
  if (bytes.length > MAX_BYTES) throw new Error(`${name} is ${bytes.length} bytes, over ${MAX_BYTES}`);
  writeFileSync(join(OUT_DIR, name), bytes);
  console.log(`wrote public/textures/${name} (${bytes.length} bytes)`);
}

function check(cond: boolean, what: string): void {
  if (!cond) throw new Error(`verification failed: ${what}`);
}

// ---------------------------------------------------------------------------
// PNG chunk surgery: add a tRNS colour key to an RGB PNG
// ---------------------------------------------------------------------------

function makeChunk(type: string, data: Buffer): Buffer {
  const typeAndData = Buffer.concat([Buffer.from(type, "latin1"), data]);
  const out = Buffer.alloc(4 + typeAndData.length + 4);
  out.writeUInt32BE(data.length, 0);
  typeAndData.copy(out, 4);
  out.writeUInt32BE(crc32(typeAndData) >>> 0, 4 + typeAndData.length);
  return out;
}

/** Inserts a tRNS chunk (RGB colour key, 16-bit samples) right before the first IDAT. */
function insertTrnsColorKey(file: Buffer, key: RGB): Buffer {
  check(pngColorType(file) === 2, "tRNS colour key needs an RGB (colour type 2) PNG");
  let pos = 8; // after the signature
  while (pos < file.length) {
    const length = file.readUInt32BE(pos);
    const type = file.toString("latin1", pos + 4, pos + 8);
    if (type === "tRNS") throw new Error("PNG already has a tRNS chunk");
    if (type === "IDAT") {
      const data = Buffer.alloc(6);
      data.writeUInt16BE(key[0], 0);
      data.writeUInt16BE(key[1], 2);
      data.writeUInt16BE(key[2], 4);
      return Buffer.concat([file.subarray(0, pos), makeChunk("tRNS", data), file.subarray(pos)]);
    }
    pos += 12 + length;
  }
  throw new Error("no IDAT chunk found");
}

// ---------------------------------------------------------------------------
// marble.png
// ---------------------------------------------------------------------------

function marble(): void {
  const fbm = makeFbm(11, 4, 5, 0.55);
  const warp = makeFbm(23, 2, 3, 0.5);
  const data = newImage();
  const base: RGB = [236, 231, 222];
  const vein: RGB = [78, 84, 98];
  const tint: RGB = [205, 190, 170];
  for (let y = 0; y < SIZE; y++) {
    for (let x = 0; x < SIZE; x++) {
      const n = fbm(x, y);
      // Diagonal bands (2 periods across, 1 down: tileable), bent by the turbulence.
      const phase = (2 * Math.PI * (2 * x + y)) / SIZE + 7 * n + 3 * warp(x, y);
      const s = Math.abs(Math.sin(phase)); // 0 on the vein
      const veinT = Math.pow(1 - s, 6); // thin dark veins
      const cloud = mixRGB(base, tint, Math.max(0, Math.min(1, (n - 0.35) * 1.6)));
      setPixel(data, x, y, mixRGB(cloud, vein, veinT * 0.85));
    }
  }
  write("marble.png", encodePng(data, 2));
}

// ---------------------------------------------------------------------------
// bricks.jpg
// ---------------------------------------------------------------------------

function bricks(): void {
  const BW = 64; // brick pitch, 4 across
  const BH = 32; // course height, 8 down
  const MORTAR = 4;
  const grain = makeFbm(37, 32, 2, 0.5);
  const blotch = makeFbm(41, 8, 3, 0.5);
  const rand = seededRandom(97);
  // One shade per brick (rows × bricks per row), drawn before the pixel loop.
  const shades: number[] = [];
  for (let i = 0; i < (SIZE / BH) * (SIZE / BW); i++) shades.push(rand());
  const data = newImage();
  const mortar: RGB = [188, 182, 170];
  const dark: RGB = [120, 42, 30];
  const light: RGB = [176, 78, 52];
  for (let y = 0; y < SIZE; y++) {
    const row = Math.floor(y / BH);
    const offset = row % 2 === 0 ? 0 : BW / 2;
    for (let x = 0; x < SIZE; x++) {
      const xs = (x + offset) % SIZE;
      const col = Math.floor(xs / BW);
      const inMortar = y % BH < MORTAR || xs % BW < MORTAR;
      const g = grain(x, y);
      let c: RGB;
      if (inMortar) {
        c = mixRGB(mortar, [150, 146, 138], g);
      } else {
        const shade = shades[row * (SIZE / BW) + col]!;
        c = mixRGB(dark, light, 0.25 + 0.6 * shade);
        c = mixRGB(c, [70, 30, 24], Math.max(0, blotch(x, y) - 0.55) * 1.5);
        const k = 0.85 + 0.3 * g;
        c = [c[0] * k, c[1] * k, c[2] * k];
      }
      setPixel(data, x, y, c);
    }
  }
  const jpg = jpeg.encode({ width: SIZE, height: SIZE, data }, 85);
  write("bricks.jpg", jpg.data);
}

// ---------------------------------------------------------------------------
// stencil.png: a perforated metal plate, holes keyed out by tRNS
// ---------------------------------------------------------------------------

function stencil(): void {
  const data = newImage();
  const isHole = new Uint8Array(SIZE * SIZE);
  const CELL = 32; // 8×8 holes
  const grain = makeFbm(53, 16, 3, 0.5);
  for (let y = 0; y < SIZE; y++) {
    for (let x = 0; x < SIZE; x++) {
      const cx = (x % CELL) - CELL / 2 + 0.5;
      const cy = (y % CELL) - CELL / 2 + 0.5;
      const cellRow = Math.floor(y / CELL);
      const cellCol = Math.floor(x / CELL);
      // Alternate round holes and star-shaped holes in a checker of cells.
      const r = Math.hypot(cx, cy);
      const ang = Math.atan2(cy, cx);
      const star = (cellRow + cellCol) % 2 === 1;
      const limit = star ? 8 + 4 * Math.cos(5 * ang) : 10;
      if (r < limit) {
        isHole[y * SIZE + x] = 1;
        setPixel(data, x, y, [0, 0, 0]);
      } else {
        // Painted steel: teal with a bevel ring around each hole. Never pure black.
        const ring = Math.max(0, 1 - Math.abs(r - limit - 2) / 2);
        const g = grain(x, y);
        const c = mixRGB([40, 150, 160], [20, 95, 110], g);
        const lit = mixRGB(c, [200, 235, 235], ring * 0.6);
        setPixel(data, x, y, [Math.max(1, lit[0]), Math.max(1, lit[1]), Math.max(1, lit[2])]);
      }
    }
  }
  const file = insertTrnsColorKey(encodePng(data, 2), [0, 0, 0]);

  // Verify: pngjs decodes the colour key, so holes come back with alpha 0, the rest 255.
  const decoded = PNG.sync.read(file);
  check(pngColorType(file) === 2, "stencil.png is colour type 2");
  let holes = 0;
  for (let i = 0; i < SIZE * SIZE; i++) {
    const a = decoded.data[i * 4 + 3]!;
    if (isHole[i]) {
      check(a === 0, `stencil.png texel ${i} (black) decodes with alpha 0`);
      holes++;
    } else {
      check(a === 255, `stencil.png texel ${i} (not black) decodes opaque`);
    }
  }
  check(holes > 0, "stencil.png has transparent texels");
  console.log(`  stencil.png: tRNS verified, ${holes} of ${SIZE * SIZE} texels decode with alpha 0`);
  write("stencil.png", file);
}

// ---------------------------------------------------------------------------
// leaves.png: RGBA leaves on a transparent background
// ---------------------------------------------------------------------------

function leaves(): void {
  const data = newImage(); // all zero: transparent black
  const rand = seededRandom(71);
  const shade = makeFbm(61, 16, 2, 0.5);
  const palette: RGB[] = [
    [62, 140, 48],
    [98, 165, 52],
    [150, 170, 40],
    [196, 120, 30],
    [170, 60, 28],
  ];
  for (let n = 0; n < 26; n++) {
    const cx = rand() * SIZE;
    const cy = rand() * SIZE;
    const len = 26 + rand() * 22; // half-length along the midrib
    const wid = len * (0.38 + rand() * 0.14);
    const ang = rand() * Math.PI * 2;
    const color = palette[Math.floor(rand() * palette.length)]!;
    const ca = Math.cos(ang);
    const sa = Math.sin(ang);
    const reach = Math.ceil(len + 3);
    for (let dy = -reach; dy <= reach; dy++) {
      for (let dx = -reach; dx <= reach; dx++) {
        // Leaf frame: u along the midrib in [-1, 1], v across.
        const u = (dx * ca + dy * sa) / len;
        const v = (-dx * sa + dy * ca) / wid;
        // Pointed leaf outline: half-width (1 - u²) tapered towards the tip.
        const halfWidth = (1 - u * u) * (1 - 0.25 * u);
        const inBlade = Math.abs(u) <= 1 && Math.abs(v) <= halfWidth;
        // Short stalk behind the blade.
        const inStalk = u < -1 && u > -1.18 && Math.abs(v * wid) < 1.2;
        if (!inBlade && !inStalk) continue;
        // Wrap so the texture tiles.
        const x = (((Math.round(cx) + dx) % SIZE) + SIZE) % SIZE;
        const y = (((Math.round(cy) + dy) % SIZE) + SIZE) % SIZE;
        let c: RGB = color;
        // Midrib and side veins a little lighter, edges a little darker.
        const midrib = Math.abs(v * wid) < 0.8;
        const sideVein = Math.abs(Math.sin((u * 4.5 + Math.abs(v) * 1.6) * Math.PI)) < 0.12;
        if (inStalk || midrib) c = mixRGB(c, [230, 220, 150], 0.45);
        else if (sideVein) c = mixRGB(c, [230, 220, 150], 0.22);
        const edge = inBlade ? Math.abs(v) / Math.max(halfWidth, 1e-6) : 0;
        const k = (0.8 + 0.35 * shade(x, y)) * (1 - 0.3 * edge * edge);
        setPixel(data, x, y, [c[0] * k, c[1] * k, c[2] * k], 255);
      }
    }
  }
  const file = encodePng(data, 6);

  const decoded = PNG.sync.read(file);
  check(pngColorType(file) === 6, "leaves.png is colour type 6 (RGBA)");
  let clear = 0;
  for (let i = 0; i < SIZE * SIZE; i++) if (decoded.data[i * 4 + 3] === 0) clear++;
  check(clear > 0 && clear < SIZE * SIZE, "leaves.png has both transparent and opaque texels");
  console.log(`  leaves.png: ${clear} of ${SIZE * SIZE} texels have alpha 0`);
  write("leaves.png", file);
}

// ---------------------------------------------------------------------------
// keyed.png: cheese with exact 00FF00 holes (cut by tex_cut / tex_color_cut)
// ---------------------------------------------------------------------------

function keyed(): void {
  const data = newImage();
  const rand = seededRandom(89);
  const holes: { x: number; y: number; r: number }[] = [];
  for (let i = 0; i < 22; i++) holes.push({ x: rand() * SIZE, y: rand() * SIZE, r: 7 + rand() * 16 });
  const grain = makeFbm(83, 8, 4, 0.5);
  const KEY: RGB = [0, 255, 0];
  let keyed = 0;
  for (let y = 0; y < SIZE; y++) {
    for (let x = 0; x < SIZE; x++) {
      let rim = 0;
      let inHole = false;
      for (const h of holes) {
        // Toroidal distance so the texture tiles.
        let dx = Math.abs(x + 0.5 - h.x);
        let dy = Math.abs(y + 0.5 - h.y);
        dx = Math.min(dx, SIZE - dx);
        dy = Math.min(dy, SIZE - dy);
        const d = Math.hypot(dx, dy);
        if (d < h.r) inHole = true;
        else rim = Math.max(rim, 1 - (d - h.r) / 4);
      }
      if (inHole) {
        setPixel(data, x, y, KEY);
        keyed++;
      } else {
        // Warm yellow, darker round each hole. Red channel stays high: never 00FF00.
        const c = mixRGB([250, 206, 70], [232, 170, 40], grain(x, y));
        setPixel(data, x, y, mixRGB(c, [190, 120, 25], Math.max(0, rim) * 0.7));
      }
    }
  }
  const file = encodePng(data, 2);

  const decoded = PNG.sync.read(file);
  check(pngColorType(file) === 2, "keyed.png is colour type 2 (RGB)");
  let found = 0;
  for (let i = 0; i < SIZE * SIZE; i++) {
    const [r, g, b] = [decoded.data[i * 4]!, decoded.data[i * 4 + 1]!, decoded.data[i * 4 + 2]!];
    if (r === 0 && g === 255 && b === 0) found++;
  }
  check(found === keyed && found > 0, "keyed.png has exactly the 00FF00 hole texels");
  console.log(`  keyed.png: ${found} texels are exactly 00FF00`);
  write("keyed.png", file);
}

mkdirSync(OUT_DIR, { recursive: true });
marble();
bricks();
stencil();
leaves();
keyed();
