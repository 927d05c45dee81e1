/**
 * The one table of the `.rt` language: every block, every key, its value type, arity, default
 * and a one-line doc. The parser validates against it, the compiler reads defaults from it, the
 * editor's completion and hover docs show it, and `docs/scene-language.md` is generated from it.
 */

export type BlockName = 'global' | 'eye' | 'light' | 'item' | 'group';

/** How a key's values are read. Each kind fixes the token syntax; arity is in the key spec. */
export type ValueKind =
  /** Decimal numbers (sign, leading dot and exponent allowed). */
  | 'number'
  /** Whole-scale percentages: `reflect 20` means 0.2. Read as a number. */
  | 'percent'
  /** Angles in degrees. Read as numbers. */
  | 'degrees'
  /** Six hex digits `RRGGBB`, either case. */
  | 'colour'
  /** 0 or 1. */
  | 'flag'
  /** A whole number. */
  | 'integer'
  /** The rest of the line, as written (a file path). */
  | 'path'
  /** One word out of `choices`. */
  | 'choice';

export interface KeySpec {
  readonly block: BlockName;
  readonly key: string;
  readonly kind: ValueKind;
  /** Fewest and most values the key takes. */
  readonly minValues: number;
  readonly maxValues: number;
  /** The default as it would be written in a file, or `null` when the key has none. */
  readonly defaultText: string | null;
  /** One line, shown in completions, hover docs and the reference. */
  readonly doc: string;
  /** Allowed words for `choice` keys. */
  readonly choices?: readonly string[];
  /** Inclusive bounds checked on every numeric value (after reading, before scaling). */
  readonly min?: number;
  readonly max?: number;
  /** The key must be present in its block. */
  readonly required?: boolean;
}

export interface BlockSpec {
  readonly name: BlockName;
  /** `global` and `eye` appear once; a later block overrides keys of an earlier one. */
  readonly single: boolean;
  readonly doc: string;
}

/** The largest image side the renderer accepts, in pixels. */
export const MAX_IMAGE_SIDE = 8192;
/** Cap on `max_reflect`: each bounce is one level of recursion in the tracer. */
export const MAX_BOUNCES = 100;
/**
 * The most secondary rays one camera ray may lead to. A ray that meets an item that both
 * reflects and lets light through splits in two, so between such items the tree can double at
 * every bounce (2^100 rays at `max_reflect 100`); past this many the tracer stops splitting and
 * the compiler warns of it. The deepest tree of any corpus or project scene holds 50 rays.
 */
export const MAX_TREE_RAYS = 4096;
/** Cap on the random rays per sample (`highdef u n`). */
export const MAX_RANDOM_RAYS = 64;
/**
 * The longest scene text read, in UTF-16 code units (and the largest scene file, in bytes): the
 * million-sphere benchmark scene is 84 MB, and anything far larger is surely a mistake.
 */
export const MAX_SCENE_LENGTH = 128 * 1024 * 1024;
/**
 * Bounds on `refract_index`. Below 1 Snell's law would bend light away from the normal on entering
 * (no transparent material does in visible light) and Schlick's approximation no longer holds;
 * the densest transparent materials are under 4.1 (germanium, in infrared), so 10 leaves room
 * without letting a typo (15 for 1.5) pass.
 */
export const MIN_REFRACT_INDEX = 1;
export const MAX_REFRACT_INDEX = 10;
/** Cap on a light's `samples`: shadow rays per light per hit, each as dear as a whole point light. */
export const MAX_SHADOW_SAMPLES = 256;
/** Cap on `pnoise_octave`: beyond ~30 octaves 2^i overflows the noise lattice's precision. */
export const MAX_NOISE_OCTAVES = 24;

/**
 * Where each pixel's camera rays go (`global.sampling`), as the language writes them; the packer
 * maps them to the layout's `SamplingTag` in this order.
 */
export const SAMPLING_STRATEGIES = ['corner', 'middle', 'grid', 'random', 'jittered', 'adaptive'] as const;
export type SamplingStrategy = (typeof SAMPLING_STRATEGIES)[number];
/**
 * The largest k (`highdef u`) a strategy other than `corner` accepts: k×k rays per pixel, so 64
 * rays, about what `highdef 1 64` (65) allows the corner strategy.
 */
export const MAX_SAMPLING_GRID = 8;
/**
 * The default `sampling_threshold`, in 8-bit colour steps: a difference of 16 (about 6%) is
 * what a stair step on an edge or a checker border shows, while the smooth shading of a curved
 * surface changes by a few steps from pixel to pixel and is left alone.
 */
export const DEFAULT_SAMPLING_THRESHOLD = 16;

/**
 * The light transport (`global.integrator`), as the language writes it; the packer maps it to the
 * layout's `IntegratorTag` in this order. `whitted` is the 2012 model; `path` is path tracing.
 */
export const INTEGRATORS = ['whitted', 'path'] as const;
export type IntegratorName = (typeof INTEGRATORS)[number];
/** Cap on `spp`: samples per pixel a path traced image accumulates. */
export const MAX_SAMPLES_PER_PIXEL = 65536;
/** Cap on `bounces`: scattering events on one path (past a few dozen, Russian roulette ends nearly every path). */
export const MAX_PATH_BOUNCES = 64;
/**
 * Cap on the power keys (`sky_power`, `emit_power`, a light's `power`): a multiplier of linear
 * radiance or intensity. A lamp a few units from a surface of the 2012 scenes' sizes (hundreds of
 * units) needs a power in the ten thousands; 1e9 leaves room for any scale while catching a stray
 * run of digits, which would only turn the image white.
 */
export const MAX_POWER = 1e9;
/** Bounds on `exposure`, in stops: 2^±20 is a factor of about a million either way. */
export const MAX_EXPOSURE = 20;

export const SHAPE_TYPES = ['plane', 'sphere', 'cylinder', 'cone', 'portal', 'mesh'] as const;
export type ShapeType = (typeof SHAPE_TYPES)[number];

export const BLOCKS: readonly BlockSpec[] = [
  { name: 'global', single: true, doc: 'Image size, lens, supersampling, bounces and ambient light.' },
  { name: 'eye', single: true, doc: 'The camera: where it stands and how it is turned. It looks along +x; z is up.' },
  { name: 'light', single: false, doc: 'A coloured light: a point casting hard shadows, or with size and samples a disc casting soft ones.' },
  { name: 'item', single: false, doc: 'A shape with its transform, colour, surface pattern and material.' },
  { name: 'group', single: false, doc: 'Draws one copy of every item whose group_id is this id, moved, turned and scaled.' },
];

const numberKey = (
  block: BlockName,
  key: string,
  kind: ValueKind,
  count: number,
  defaultText: string | null,
  doc: string,
  extra: Partial<KeySpec> = {},
): KeySpec => ({ block, key, kind, minValues: count, maxValues: count, defaultText, doc, ...extra });

export const KEYS: readonly KeySpec[] = [
  // global
  numberKey('global', 'width', 'integer', 1, '640', 'Width of the image, in pixels.', { min: 1, max: MAX_IMAGE_SIDE }),
  numberKey('global', 'height', 'integer', 1, '480', 'Height of the image, in pixels.', { min: 1, max: MAX_IMAGE_SIDE }),
  numberKey('global', 'distscreen', 'number', 1, '1000',
    'Distance from the eye to the screen plane, in pixels; a larger value is a longer lens.', { min: 1e-6 }),
  {
    block: 'global', key: 'highdef', kind: 'number', minValues: 1, maxValues: 2, defaultText: '1 0',
    doc: 'u [n]: trace u× the image size (u > 1 supersamples on a grid, u < 1 drafts), or k×k rays per pixel for sampling other than corner; n extra random rays per sample (corner only).',
  },
  {
    block: 'global', key: 'sampling', kind: 'choice', minValues: 1, maxValues: 1, defaultText: 'corner',
    choices: SAMPLING_STRATEGIES,
    doc: 'Where each pixel\'s rays go: corner (2012: u×u samples at their corners), middle, grid, random, jittered (k×k for highdef k), or adaptive (a centre ray, k×k jittered where neighbours differ).',
  },
  numberKey('global', 'sampling_threshold', 'number', 1, String(DEFAULT_SAMPLING_THRESHOLD),
    'For sampling adaptive: a pixel is refined when a channel differs from a neighbour\'s by more than this many 1/255 steps.',
    { min: 0, max: 255 }),
  numberKey('global', 'max_reflect', 'integer', 1, '10',
    'How many bounces (reflection, transparency, portal) a ray may take.', { min: 0, max: MAX_BOUNCES }),
  numberKey('global', 'l_color', 'colour', 1, '000000', 'Colour of the ambient light.'),
  numberKey('global', 'l_intensity', 'percent', 1, '0', 'Strength of the ambient light, in percent of l_color.'),
  {
    block: 'global', key: 'integrator', kind: 'choice', minValues: 1, maxValues: 1, defaultText: 'whitted', choices: INTEGRATORS,
    doc: 'The light transport: whitted (2012: direct light, perfect mirrors, flat ambient) or path (physically based path tracing, converging over spp samples).',
  },
  numberKey('global', 'spp', 'integer', 1, '64', 'With integrator path: samples per pixel to accumulate.', { min: 1, max: MAX_SAMPLES_PER_PIXEL }),
  numberKey('global', 'bounces', 'integer', 1, '8',
    'With integrator path: the most scattering events on a path (0: only emitters are seen; 1: direct light).', { min: 0, max: MAX_PATH_BOUNCES }),
  numberKey('global', 'sky', 'colour', 1, '000000', 'With integrator path: the colour of the uniform environment that lights the scene from every direction.'),
  numberKey('global', 'sky_power', 'number', 1, '1', 'With integrator path: the sky\'s radiance is its colour (decoded from sRGB) times this.', { min: 0, max: MAX_POWER }),
  numberKey('global', 'exposure', 'number', 1, '0', 'With integrator path: scales the image by 2^exposure (stops) before it is encoded to sRGB.',
    { min: -MAX_EXPOSURE, max: MAX_EXPOSURE }),
  // eye
  numberKey('eye', 'coords', 'number', 3, '0 0 0', 'Position of the eye.'),
  numberKey('eye', 'rot', 'degrees', 3, '0 0 0', 'Rotation of the eye, degrees about x, y and z.'),
  numberKey('eye', 'aperture', 'number', 1, '0',
    'With integrator path: the radius of the eye\'s thin lens, in scene units, for depth of field; 0 is a pinhole (all in focus).', { min: 0 }),
  numberKey('eye', 'focus', 'number', 1, null,
    'With integrator path: the distance along the view axis that is in focus. Default: distscreen, the distance to the screen.', { min: 1e-9 }),
  // light
  numberKey('light', 'coords', 'number', 3, '0 0 0', 'Position of the light.'),
  numberKey('light', 'color', 'colour', 1, 'FFFFFF', 'Colour of the light.'),
  numberKey('light', 'size', 'number', 1, '0',
    'Diameter of the light, a disc facing the point it lights, for soft shadows; 0 is a point light (hard shadows).', { min: 0 }),
  numberKey('light', 'samples', 'integer', 1, '1',
    'Shadow rays per hit towards a light with size, at spread points of its disc; the light shows by the share that gets through.',
    { min: 1, max: MAX_SHADOW_SAMPLES }),
  numberKey('light', 'power', 'number', 1, '1',
    'With integrator path: the light\'s radiant intensity per steradian is its colour (decoded from sRGB) times this; a light with size is a disc of the same total power.',
    { min: 0, max: MAX_POWER }),
  // item
  {
    block: 'item', key: 'type', kind: 'choice', minValues: 1, maxValues: 1, defaultText: null, required: true,
    choices: SHAPE_TYPES, doc: 'The shape: plane, sphere, cylinder, cone, portal, or mesh (triangles from the OBJ file that mesh names).',
  },
  numberKey('item', 'coords', 'number', 3, '0 0 0', 'Translation of the item.'),
  numberKey('item', 'rot', 'degrees', 3, '0 0 0', 'Rotation of the item, degrees about x, y and z (applied z first).'),
  numberKey('item', 'scale', 'number', 1, '1',
    'Uniform scale of the item about its own origin, before rot and coords (a mesh is drawn in its file\'s units times this).', { min: 1e-9 }),
  numberKey('item', 'radius', 'number', 1, '2',
    'Sphere or cylinder radius; portal size; for a cone the squared slope k in x²+y² = k·z².', { min: 0 }),
  numberKey('item', 'color', 'colour', 1, 'FFFFFF', 'Base colour.'),
  numberKey('item', 'color2', 'colour', 1, null,
    'Second colour for checkerboard and noise; by default 1 − color per channel.'),
  numberKey('item', 'reflect', 'percent', 1, '0', 'Mirror share, in percent.', { min: 0, max: 100 }),
  numberKey('item', 'opacity', 'percent', 1, '100', '100 is opaque; less lets the ray through, straight on (bent, with refract_index).', { min: 0, max: 100 }),
  numberKey('item', 'refract_index', 'number', 1, null,
    'Index of refraction of a see-through item (glass 1.5, water 1.33): light through it bends and partly reflects, and shadow rays pass it. Default none: straight through.',
    { min: MIN_REFRACT_INDEX, max: MAX_REFRACT_INDEX }),
  numberKey('item', 'brightness', 'percent', 1, '0', 'Added to every channel of the colour before lighting, in percent.'),
  numberKey('item', 'intensity', 'percent', 1, '100', 'Scales the light the item receives (not its ambient term), in percent.'),
  { block: 'item', key: 'emit', kind: 'colour', minValues: 1, maxValues: 1, defaultText: null,
    doc: 'With integrator path: the item emits light of this colour towards its outward side. Default: none.' },
  numberKey('item', 'emit_power', 'number', 1, '1', 'With integrator path: the emitted radiance is the emit colour (decoded from sRGB) times this.',
    { min: 0, max: MAX_POWER }),
  numberKey('item', 'roughness', 'percent', 1, '0',
    'With integrator path: 0 is a perfect mirror; more makes the reflect share glossy (GGX, α = (roughness/100)²).', { min: 0, max: 100 }),
  numberKey('item', 'limits', 'number', 6, '0 0 0 0 0 0',
    'Object-space box xmin xmax ymin ymax zmin zmax cutting the shape; an axis with min ≥ max is not cut.'),
  numberKey('item', 'checkerboard', 'number', 1, null, 'Checker square size (two colours: color and color2).', { min: 1e-9 }),
  { block: 'item', key: 'tex', kind: 'path', minValues: 1, maxValues: 1, defaultText: null,
    doc: 'Texture image (PNG or JPEG), relative to the scene file.' },
  numberKey('item', 'tex_rep', 'flag', 1, '0', '1 repeats the texture; 0 shows it once, the item colour elsewhere.'),
  numberKey('item', 'tex_coef', 'number', 1, '1', 'Texture scale factor: texel coordinates are multiplied by it.'),
  numberKey('item', 'tex_cut', 'flag', 1, '0', '1 makes texels of exactly tex_color_cut transparent.'),
  numberKey('item', 'tex_color_cut', 'colour', 1, null, 'The texel colour made transparent when tex_cut is 1.'),
  numberKey('item', 'pnoise', 'integer', 1, '0',
    'Perlin noise: 0 none, 1 plain, 2 rings (frac(20·noise)), 3 cos(noise).', { min: 0, max: 3 }),
  numberKey('item', 'pnoise_freq', 'number', 1, '1', 'Base frequency of the noise.'),
  numberKey('item', 'pnoise_octave', 'integer', 1, '1', 'How many octaves of noise are summed.', { min: 0, max: MAX_NOISE_OCTAVES }),
  numberKey('item', 'pnoise_pers', 'number', 1, '1', 'Persistence: octave i is weighted by pnoise_pers^i.'),
  { block: 'item', key: 'mesh', kind: 'path', minValues: 1, maxValues: 1, defaultText: null,
    doc: 'For type mesh: the Wavefront OBJ file of its triangles, relative to the scene file (read like tex).' },
  numberKey('item', 'smooth', 'flag', 1, '0', 'For type mesh: 1 interpolates vertex normals across faces; 0 shades each face flat.'),
  numberKey('item', 'group_id', 'integer', 1, null, 'Makes the item a template of group id, drawn only through its groups.'),
  numberKey('item', 'portal_id', 'integer', 1, null, 'Two portals with the same id are a pair.'),
  // group
  numberKey('group', 'id', 'integer', 1, null, 'Which templates (items with this group_id) the group draws.', { required: true }),
  numberKey('group', 'coords', 'number', 3, '0 0 0', 'Translation of the group.'),
  numberKey('group', 'rot', 'degrees', 3, '0 0 0', 'Rotation of the group, degrees about x, y and z.'),
  numberKey('group', 'size_mul', 'number', 1, '1', 'Uniform scale of the group.', { min: 1e-9 }),
];

// Lookups by block, then key: the parser asks for every entry of a file, so no string is built per ask.
const keysByBlock = new Map<string, Map<string, KeySpec>>(BLOCKS.map((block) => [block.name, new Map()]));
for (const spec of KEYS) keysByBlock.get(spec.block)!.set(spec.key, spec);
const blockKeys = new Map<string, KeySpec[]>(BLOCKS.map((block) => [block.name, KEYS.filter((spec) => spec.block === block.name)]));
const blockIndex = new Map<string, BlockSpec>(BLOCKS.map((spec) => [spec.name, spec]));

/** The spec of `key` in `block`, or undefined when the block has no such key. */
export function keySpec(block: BlockName, key: string): KeySpec | undefined {
  return keysByBlock.get(block)?.get(key);
}

/** The spec of a block by name, or undefined when there is no such block. */
export function blockSpec(name: string): BlockSpec | undefined {
  return blockIndex.get(name);
}

/** Every key of one block, in table order. */
export function keysOf(block: BlockName): readonly KeySpec[] {
  return blockKeys.get(block) ?? [];
}

/** A short human description of what a key expects, as used in diagnostics: `3 numbers`. */
export function describeExpected(spec: KeySpec): string {
  const count =
    spec.minValues === spec.maxValues ? `${spec.minValues}` : `${spec.minValues} or ${spec.maxValues}`;
  const plural = spec.maxValues > 1;
  switch (spec.kind) {
    case 'colour':
      return 'a colour RRGGBB (six hex digits)';
    case 'flag':
      return '0 or 1';
    case 'path':
      return 'a file path';
    case 'choice':
      return `one of ${(spec.choices ?? []).join(', ')}`;
    case 'integer':
      return plural ? `${count} whole numbers` : '1 whole number';
    case 'percent':
      return '1 number (a percentage)';
    case 'degrees':
      return `${count} numbers (degrees)`;
    case 'number':
      return plural ? `${count} numbers` : '1 number';
  }
}
