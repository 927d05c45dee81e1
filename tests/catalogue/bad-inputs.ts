/**
 * The catalogue of bad inputs (docs/bad-inputs.md is its table): every class, the scene or file
 * that shows it, and what each host must answer — the first diagnostic of the row's kind, with
 * its line and column. tests/unit/bad-inputs.test.ts runs every row through the CLI and
 * tests/e2e/bad-inputs.test.ts through the page.
 */

import { encodePng } from '../../src/node/png.ts';
import { MAX_DRAWN_ITEMS, MAX_MESH_TRIANGLES } from '../../src/scene-lang/index.ts';

export interface Expected {
  readonly severity: 'error' | 'warning';
  /** 1-based; null for a problem of the whole file (the CLI prints `FILE: error: …`). */
  readonly line: number | null;
  readonly column: number | null;
  /** The start of the message as the host prints it after `line:column: severity: `, or a pattern for all of it. */
  readonly message: string | RegExp;
}

export interface BadInput {
  /** Also the row's anchor in docs/bad-inputs.md. */
  readonly id: string;
  /** The scene's text; for the CLI written as UTF-8 unless `sceneBytes` is given. */
  readonly scene: string;
  /** The scene file's bytes in the CLI, for inputs that are not text. */
  readonly sceneBytes?: () => Uint8Array;
  /** Texture files beside the scene (CLI), served at the same path by the test's route (page). */
  readonly files?: Readonly<Record<string, () => Uint8Array>>;
  /** What the CLI prints; absent where the class cannot happen there. */
  readonly cli?: Expected;
  /** What the page shows; absent where the class cannot happen in a page (a file's bytes). */
  readonly page?: Expected;
}

const error = (line: number | null, column: number | null, message: string | RegExp): Expected => ({ severity: 'error', line, column, message });
const warning = (line: number, column: number, message: string | RegExp): Expected => ({ severity: 'warning', line, column, message });

/** An item drawn so that scenes about other things are not empty. */
const SPHERE = 'item {\n type sphere\n}\n';

/** A texture folder that the page's route serves and the CLI test writes beside the scene. */
export const TEXTURE_FOLDER = 'catalogue';
/** How a scene in the gallery (`scenes/NAME.rt`) and in the CLI's temporary folder names a catalogue texture. */
const texturePath = (name: string) => `../public/textures/${TEXTURE_FOLDER}/${name}`;

const tinyPng = () => new Uint8Array(encodePng({ width: 4, height: 4, data: new Uint8Array(64).fill(200) }));
/** A PNG signature and an IHDR chunk claiming width × height (the CRC is not checked before the size). */
function pngHeader(width: number, height: number): Uint8Array {
  const bytes = new Uint8Array(33);
  bytes.set([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13, 0x49, 0x48, 0x44, 0x52]);
  const view = new DataView(bytes.buffer);
  view.setUint32(16, width);
  view.setUint32(20, height);
  bytes.set([8, 6, 0, 0, 0], 24);
  return bytes;
}
/** A JPEG start and a baseline frame header claiming width × height (16 bits each, as JPEG allows). */
function jpegHeader(width: number, height: number): Uint8Array {
  return new Uint8Array([0xff, 0xd8, 0xff, 0xc0, 0x00, 0x11, 0x08, height >> 8, height & 255, width >> 8, width & 255, 3, 1, 0x22, 0, 2, 0x11, 1, 3, 0x11, 1]);
}
const texturedScene = (name: string) => `item {\n type plane\n tex ${texturePath(name)}\n}\n`;
const texturedRow = (id: string, file: string, bytes: (() => Uint8Array) | null, message: string, pageMessage = message): BadInput => ({
  id,
  scene: texturedScene(file),
  files: bytes ? { [file]: bytes } : undefined,
  cli: warning(3, 6, `tex: cannot use "${texturePath(file)}": ${message}`),
  page: warning(3, 6, `tex: cannot use "${texturePath(file)}": ${pageMessage}`),
});

/** A mesh item drawing the catalogue file `name` (kept beside the textures, under the same folder rules). */
const meshScene = (name: string) => `item {\n type mesh\n mesh ${texturePath(name)}\n}\n`;
const SQUARE_OBJ = 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n';
const text = (obj: string) => () => new TextEncoder().encode(obj);
/**
 * A row whose OBJ file has a problem: the warning is on the scene's `mesh` path (3:7) and names
 * the file's own line and column (`obj` is the message after `mesh: `, path included).
 */
const meshRow = (id: string, file: string, bytes: (() => Uint8Array) | null, message: (path: string) => string, pageMessage = message): BadInput => ({
  id,
  scene: meshScene(file),
  files: bytes ? { [file]: bytes } : undefined,
  cli: warning(3, 7, `mesh: ${message(texturePath(file))}`),
  page: warning(3, 7, `mesh: ${pageMessage(texturePath(file))}`),
});
/** One polygon of `corners` corners over three vertices: corners − 2 triangles, in a file of about 2 bytes a corner. */
const bigPolygon = (corners: number) => () => new TextEncoder().encode(`v 0 0 0\nv 1 0 0\nv 0 1 0\nf${' 1 2 3'.repeat(Math.ceil(corners / 3)).slice(0, 2 * corners)}\nf 1 2 3\n`);

/** Seeded bytes that are not UTF-8 (and not text of any kind). */
function binaryJunk(): Uint8Array {
  const bytes = new Uint8Array(4096);
  let state = 12345;
  for (let i = 0; i < bytes.length; i++) {
    state = (Math.imul(state, 1103515245) + 12345) >>> 0;
    bytes[i] = state >>> 24;
  }
  bytes[0] = 0xc3; // a lead byte followed by one that cannot continue it
  bytes[1] = 0x28;
  return bytes;
}

function tooManyItems(): string {
  // 1000 templates drawn by enough groups to pass the limit by one group's worth.
  const templates = 1000;
  const groups = Math.floor(MAX_DRAWN_ITEMS / templates) + 1;
  return 'item {\n type sphere\n group_id 1\n}\n'.repeat(templates) + 'group {\n id 1\n}\n'.repeat(groups);
}
const TOO_MANY_GROUP_LINE = 4 * 1000 + 3 * Math.floor(MAX_DRAWN_ITEMS / 1000) + 2;

const SCENE_50_MB = 50 * 1024 * 1024;
/** One byte past MAX_SCENE_LENGTH (128 MiB). */
const SCENE_OVER_LIMIT = 128 * 1024 * 1024 + 1;

export const BAD_INPUTS: readonly BadInput[] = [
  { id: 'unknown-block', scene: 'sphere {\n radius 3\n}\n', cli: error(1, 1, 'unknown block "sphere"'), page: error(1, 1, 'unknown block "sphere"') },
  { id: 'unknown-key', scene: 'item {\n type sphere\n bump 3\n}\n', cli: warning(3, 2, 'unknown key "bump" in item'), page: warning(3, 2, 'unknown key "bump" in item') },
  {
    id: 'misspelt-key',
    scene: 'item {\n type sphere\n radis 3\n}\n',
    cli: warning(3, 2, 'unknown key "radis" in item (did you mean "radius"?)'),
    page: warning(3, 2, 'unknown key "radis" in item (did you mean "radius"?)'),
  },
  {
    id: 'colour-with-hash',
    scene: 'item {\n type sphere\n color #E0322C\n}\n',
    cli: error(3, 2, '`#` starts a comment: write colours without it (color E0322C)'),
    page: error(3, 2, '`#` starts a comment: write colours without it (color E0322C)'),
  },
  { id: 'unknown-type', scene: 'item {\n type torus\n}\n', cli: error(2, 7, 'type expects one of plane'), page: error(2, 7, 'type expects one of plane') },
  { id: 'wrong-arity', scene: 'item {\n type sphere\n coords 1 2\n}\n', cli: error(3, 9, 'coords expects 3 numbers, got 2 values'), page: error(3, 9, 'coords expects 3 numbers, got 2 values') },
  { id: 'bad-number', scene: 'item {\n type sphere\n radius 1O\n}\n', cli: error(3, 9, 'radius expects 1 number, got "1O"'), page: error(3, 9, 'radius expects 1 number, got "1O"') },
  { id: 'bad-colour', scene: 'item {\n type sphere\n color 12345G\n}\n', cli: error(3, 8, 'color expects'), page: error(3, 8, 'color expects') },
  {
    id: 'missing-close-brace',
    scene: 'item {\n type sphere\nlight {\n coords 1 2 3\n}\n',
    cli: error(1, 1, 'block "item" is not closed before the next block at line 3'),
    page: error(1, 1, 'block "item" is not closed before the next block at line 3'),
  },
  { id: 'missing-open-brace', scene: 'item\n type sphere\n}\n', cli: error(1, 1, 'expected "{" after block name "item"'), page: error(1, 1, 'expected "{" after block name "item"') },
  { id: 'extra-close-brace', scene: `${SPHERE}}\n`, cli: error(4, 1, 'unmatched "}"'), page: error(4, 1, 'unmatched "}"') },
  {
    id: 'one-line-block',
    scene: 'item { type sphere radius 3 }\n',
    cli: error(1, 20, '"radius" starts a second entry on the line of "type"'),
    page: error(1, 20, '"radius" starts a second entry on the line of "type"'),
  },
  {
    id: 'duplicate-key',
    scene: 'item {\n type sphere\n radius 3\n radius 4\n}\n',
    cli: warning(3, 2, 'radius is given again on line 4; the last one counts'),
    page: warning(3, 2, 'radius is given again on line 4; the last one counts'),
  },
  {
    id: 'unpaired-portal',
    scene: 'item {\n type portal\n portal_id 1\n}\n',
    cli: error(3, 2, 'unpaired portal: no other portal has portal_id 1'),
    page: error(3, 2, 'unpaired portal: no other portal has portal_id 1'),
  },
  {
    id: 'triple-portal',
    scene: 'item {\n type portal\n portal_id 1\n}\n'.repeat(3),
    cli: error(3, 2, 'portal_id 1 is drawn 3 times; portals pair up two by two'),
    page: error(3, 2, 'portal_id 1 is drawn 3 times; portals pair up two by two'),
  },
  { id: 'group-without-templates', scene: `group {\n id 1\n}\n${SPHERE}`, cli: warning(2, 2, 'group id 1 draws nothing'), page: warning(2, 2, 'group id 1 draws nothing') },
  {
    id: 'template-without-group',
    scene: `${SPHERE}item {\n type sphere\n group_id 2\n}\n`,
    cli: warning(6, 2, 'group_id 2 names no group, so this item is not drawn'),
    page: warning(6, 2, 'group_id 2 names no group, so this item is not drawn'),
  },
  {
    id: 'nested-group',
    scene: 'group {\n id 1\n group_id 2\n}\nitem {\n type sphere\n group_id 1\n}\n',
    cli: warning(3, 2, 'groups do not nest'),
    page: warning(3, 2, 'groups do not nest'),
  },
  {
    id: 'cyclic-group',
    scene: 'group {\n id 1\n group_id 1\n}\nitem {\n type sphere\n group_id 1\n}\n',
    cli: warning(3, 2, 'groups do not nest'),
    page: warning(3, 2, 'groups do not nest'),
  },
  { id: 'limit-width', scene: `global {\n width 8193\n}\n${SPHERE}`, cli: error(2, 8, 'width must be between 1 and 8192, got 8193'), page: error(2, 8, 'width must be between 1 and 8192, got 8193') },
  { id: 'limit-height', scene: `global {\n height 8193\n}\n${SPHERE}`, cli: error(2, 9, 'height must be between 1 and 8192, got 8193'), page: error(2, 9, 'height must be between 1 and 8192, got 8193') },
  {
    id: 'limit-traced-samples',
    scene: `global {\n width 4097\n height 4096\n highdef 2\n}\n${SPHERE}`,
    cli: error(4, 10, 'the image is traced at 8194×8192 samples'),
    page: error(4, 10, 'the image is traced at 8194×8192 samples'),
  },
  {
    id: 'limit-random-rays',
    scene: `global {\n highdef 1 65\n}\n${SPHERE}`,
    cli: error(2, 12, 'highdef n (random rays per sample) must be a whole number from 0 to 64, got 65'),
    page: error(2, 12, 'highdef n (random rays per sample) must be a whole number from 0 to 64, got 65'),
  },
  {
    id: 'limit-ray-tree',
    scene: 'global {\n max_reflect 12\n}\nitem {\n type plane\n reflect 50\n opacity 50\n}\n',
    cli: warning(2, 2, /split into up to 2\^12 rays per pixel; the tracer stops each pixel's tree at 4096 rays/),
    page: warning(2, 2, /split into up to 2\^12 rays per pixel; the tracer stops each pixel's tree at 4096 rays/),
  },
  { id: 'limit-bounces', scene: `global {\n max_reflect 101\n}\n${SPHERE}`, cli: error(2, 14, 'max_reflect must be between 0 and 100, got 101'), page: error(2, 14, 'max_reflect must be between 0 and 100, got 101') },
  {
    id: 'limit-octaves',
    scene: 'item {\n type sphere\n pnoise 1\n pnoise_octave 25\n}\n',
    cli: error(4, 16, 'pnoise_octave must be between 0 and 24, got 25'),
    page: error(4, 16, 'pnoise_octave must be between 0 and 24, got 25'),
  },
  {
    id: 'limit-refract-index',
    scene: 'item {\n type sphere\n opacity 50\n refract_index 15\n}\n',
    cli: error(4, 16, 'refract_index must be between 1 and 10, got 15'),
    page: error(4, 16, 'refract_index must be between 1 and 10, got 15'),
  },
  {
    id: 'limit-shadow-samples',
    scene: `light {\n coords 0 0 9\n size 10\n samples 300\n}\n${SPHERE}`,
    cli: error(4, 10, 'samples must be between 1 and 256, got 300'),
    page: error(4, 10, 'samples must be between 1 and 256, got 300'),
  },
  {
    id: 'limit-spp',
    scene: `global {\n integrator path\n spp 100000\n}\n${SPHERE}`,
    cli: error(3, 6, 'spp must be between 1 and 65536, got 100000'),
    page: error(3, 6, 'spp must be between 1 and 65536, got 100000'),
  },
  {
    id: 'limit-path-bounces',
    scene: `global {\n integrator path\n bounces 100\n}\n${SPHERE}`,
    cli: error(3, 10, 'bounces must be between 0 and 64, got 100'),
    page: error(3, 10, 'bounces must be between 0 and 64, got 100'),
  },
  {
    id: 'limit-sky-power',
    scene: `global {\n integrator path\n sky FFFFFF\n sky_power -1\n}\n${SPHERE}`,
    cli: error(4, 12, 'sky_power must be between 0 and 1000000000, got -1'),
    page: error(4, 12, 'sky_power must be between 0 and 1000000000, got -1'),
  },
  {
    id: 'limit-exposure',
    scene: `global {\n integrator path\n exposure 40\n}\n${SPHERE}`,
    cli: error(3, 11, 'exposure must be between -20 and 20, got 40'),
    page: error(3, 11, 'exposure must be between -20 and 20, got 40'),
  },
  {
    id: 'limit-aperture',
    scene: `eye {\n aperture -1\n}\n${SPHERE}`,
    cli: error(2, 11, 'aperture must be at least 0, got -1'),
    page: error(2, 11, 'aperture must be at least 0, got -1'),
  },
  {
    id: 'limit-focus',
    scene: `eye {\n focus 0\n}\n${SPHERE}`,
    cli: error(2, 8, 'focus must be at least 1e-9, got 0'),
    page: error(2, 8, 'focus must be at least 1e-9, got 0'),
  },
  {
    id: 'limit-light-power',
    scene: `light {\n power -5\n}\n${SPHERE}`,
    cli: error(2, 8, 'power must be between 0 and 1000000000, got -5'),
    page: error(2, 8, 'power must be between 0 and 1000000000, got -5'),
  },
  {
    id: 'limit-emit-power',
    scene: 'item {\n type sphere\n emit FFFFFF\n emit_power -2\n}\n',
    cli: error(4, 13, 'emit_power must be between 0 and 1000000000, got -2'),
    page: error(4, 13, 'emit_power must be between 0 and 1000000000, got -2'),
  },
  {
    id: 'limit-roughness',
    scene: 'item {\n type sphere\n roughness 150\n}\n',
    cli: error(3, 12, 'roughness must be between 0 and 100, got 150'),
    page: error(3, 12, 'roughness must be between 0 and 100, got 150'),
  },
  {
    id: 'path-key-in-whitted',
    scene: `global {\n spp 256\n}\n${SPHERE}`,
    cli: warning(2, 2, 'spp is read only with integrator path; this scene is traced with integrator whitted'),
    page: warning(2, 2, 'spp is read only with integrator path; this scene is traced with integrator whitted'),
  },
  {
    id: 'whitted-key-in-path',
    // Small and one sample per pixel: the CLI renders a scene whose diagnostics are warnings.
    scene: `global {\n integrator path\n width 16\n height 12\n spp 1\n}\nitem {\n type sphere\n brightness 20\n}\n`,
    cli: warning(9, 2, 'brightness is ignored with integrator path'),
    page: warning(9, 2, 'brightness is ignored with integrator path'),
  },
  {
    id: 'limit-drawn-items',
    scene: tooManyItems(),
    cli: error(TOO_MANY_GROUP_LINE, 2, `this group would bring the scene to more than ${MAX_DRAWN_ITEMS} drawn items`),
    page: error(TOO_MANY_GROUP_LINE, 2, `this group would bring the scene to more than ${MAX_DRAWN_ITEMS} drawn items`),
  },
  texturedRow('texture-missing', 'absent.png', null, 'no file at', 'no file at'),
  texturedRow('texture-not-an-image', 'words.png', () => new TextEncoder().encode('these are words, not pixels'), 'it is neither a PNG nor a JPEG file'),
  texturedRow('texture-truncated', 'cut.png', () => tinyPng().subarray(0, 50), 'it could not be decoded'),
  texturedRow('texture-huge-png-header', 'huge.png', () => pngHeader(100_000, 100_000), 'its header says 100000×100000 texels, more than the limit of 8192 on a side; it was not decoded'),
  texturedRow('texture-huge-jpeg-header', 'huge.jpg', () => jpegHeader(65_000, 65_000), 'its header says 65000×65000 texels, more than the limit of 8192 on a side; it was not decoded'),
  texturedRow('limit-texture-side', 'wide.png', () => new Uint8Array(encodePng({ width: 8193, height: 1, data: new Uint8Array(8193 * 4) })), 'its header says 8193×1 texels, more than the limit of 8192 on a side'),
  {
    id: 'texture-path-escapes',
    scene: 'item {\n type plane\n tex ../../etc/passwd\n}\n',
    cli: warning(3, 6, /^tex: cannot use "\.\.\/\.\.\/etc\/passwd": it resolves to \S*\/etc\/passwd, outside the folders textures are read from/),
    page: warning(3, 6, `tex: cannot use "../../etc/passwd": "../../etc/passwd" points above the project's folder`),
  },
  {
    id: 'texture-other-site',
    scene: 'item {\n type plane\n tex https://elsewhere.example/bricks.png\n}\n',
    // A path to the CLI, and no file of that name is beside the scene.
    cli: warning(3, 6, 'tex: cannot use "https://elsewhere.example/bricks.png": no file at'),
    page: warning(3, 6, 'tex: cannot use "https://elsewhere.example/bricks.png": it is on another site (https://elsewhere.example)'),
  },
  {
    id: 'mesh-without-path',
    scene: 'item {\n type mesh\n}\n',
    cli: error(2, 2, 'a mesh item needs mesh PATH: the Wavefront OBJ file of its triangles'),
    page: error(2, 2, 'a mesh item needs mesh PATH: the Wavefront OBJ file of its triangles'),
  },
  {
    id: 'mesh-key-on-sphere',
    scene: 'item {\n type sphere\n mesh ball.obj\n}\n',
    cli: warning(3, 2, 'mesh has no effect on a sphere; it is for type mesh'),
    page: warning(3, 2, 'mesh has no effect on a sphere; it is for type mesh'),
  },
  meshRow('mesh-missing', 'absent.obj', null, (path) => `cannot use "${path}": no file at`),
  meshRow('mesh-bad-number', 'bad-number.obj', text(SQUARE_OBJ + 'v 1 two 3\nf 1 2 3\n'), (path) => `${path}:5:5: v expects numbers, got "two"; the line is skipped`),
  meshRow('mesh-index-out-of-range', 'far.obj', text(SQUARE_OBJ + 'f 1 2 3\nf 1 2 9\n'), (path) => `${path}:6:7: v index 9 is out of range`),
  meshRow('mesh-index-zero', 'zero.obj', text(SQUARE_OBJ + 'f 0 1 2\nf 1 2 3\n'), (path) => `${path}:5:3: v index 0 names nothing: OBJ counts from 1`),
  meshRow('mesh-bad-corner', 'corner.obj', text(SQUARE_OBJ + 'f 1 2/x 3\nf 1 2 3\n'), (path) => `${path}:5:5: "2/x" is not a face corner`),
  meshRow('mesh-degenerate-face', 'two-corners.obj', text(SQUARE_OBJ + 'f 1 2\nf 1 2 3\n'), (path) => `${path}:5:1: a face needs at least 3 corners, this one has 2; it is skipped`),
  meshRow('mesh-unknown-statement', 'unknown.obj', text(SQUARE_OBJ + 'vx 1 2 3\nf 1 2 3\n'), (path) => `${path}:5:1: unknown statement "vx"; the line is skipped`),
  meshRow('mesh-unsupported', 'lines.obj', text(SQUARE_OBJ + 'f 1 2 3\nl 1 2\nl 2 3\n'), (path) => `${path}:6:1: l is not drawn: only faces (f) are (said once, at the first)`),
  meshRow('mesh-no-faces', 'points.obj', text(SQUARE_OBJ), (path) => `${path}: the file has no faces (f lines), so there is nothing to draw; the item is not drawn`),
  meshRow('limit-mesh-triangles', 'huge.obj', bigPolygon(MAX_MESH_TRIANGLES + 2),
    (path) => `${path}:5:1: the mesh has more than ${MAX_MESH_TRIANGLES} triangles by this face, the limit; the file is not used; the item is not drawn`),
  {
    id: 'mesh-path-escapes',
    scene: 'item {\n type mesh\n mesh ../../etc/passwd\n}\n',
    cli: warning(3, 7, /^mesh: cannot use "\.\.\/\.\.\/etc\/passwd": it resolves to \S*\/etc\/passwd, outside the folders meshes are read from/),
    page: warning(3, 7, `mesh: cannot use "../../etc/passwd": "../../etc/passwd" points above the project's folder`),
  },
  {
    id: 'scene-not-utf8',
    scene: 'item {\n type sph\u00ffere\n}\n',
    sceneBytes: () => new Uint8Array([...new TextEncoder().encode('item {\n type sph'), 0xff, ...new TextEncoder().encode('ere\n}\n')]),
    cli: error(2, 10, 'the scene is not UTF-8 text: byte 0xFF here does not belong to a character'),
  },
  { id: 'scene-empty', scene: '', cli: error(1, 1, 'the scene is empty'), page: error(1, 1, 'the scene is empty') },
  { id: 'scene-comments-only', scene: '# nothing yet\n\n', cli: error(1, 1, 'the scene is empty'), page: error(1, 1, 'the scene is empty') },
  {
    // Under the size limit (a million spheres are 84 MB), so it is read: all white space.
    id: 'scene-50-mb',
    scene: '',
    sceneBytes: () => new Uint8Array(SCENE_50_MB).fill(0x20),
    cli: error(1, 1, 'the scene is empty'),
  },
  {
    id: 'scene-over-limit',
    scene: '',
    sceneBytes: () => new Uint8Array(SCENE_OVER_LIMIT).fill(0x20),
    cli: error(null, null, `the file is ${SCENE_OVER_LIMIT} bytes, more than the limit`),
  },
  {
    id: 'binary-junk',
    scene: '\u0000\u0001\u00ff\u00fe{{}}}\u007f\n',
    sceneBytes: binaryJunk,
    cli: error(1, 1, 'the scene is not UTF-8 text: byte 0xC3'),
    page: error(1, 1, 'unknown block "\\u0000\\u0001ÿþ"'),
  },
];
