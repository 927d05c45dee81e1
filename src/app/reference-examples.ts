/**
 * The examples of the reference panel's Insert buttons: a block with a few of its keys, and a
 * key with a value (its default where it has one), all from the key table.
 */

import { keySpec, type BlockName, type KeySpec } from '../scene-lang/index.ts';

/** The keys a block's example shows, in this order (its required keys are among them). */
const EXAMPLE_KEYS: Readonly<Record<BlockName, readonly string[]>> = {
  global: ['width', 'height', 'distscreen', 'highdef', 'max_reflect'],
  eye: ['coords', 'rot'],
  light: ['coords', 'color'],
  item: ['type', 'coords', 'radius', 'color'],
  group: ['id', 'coords', 'rot'],
};

/** Example values of keys that have no default to show. */
const EXAMPLE_VALUES: Readonly<Record<string, string>> = {
  type: 'sphere',
  radius: '40',
  color2: '202020',
  refract_index: '1.5',
  checkerboard: '30',
  tex: '../public/textures/marble.png',
  tex_color_cut: '00FF00',
  mesh: '../public/models/icosphere-1.obj',
  group_id: '1',
  portal_id: '1',
  id: '1',
};

/** A value of each kind, for a key with neither a default nor an example above. */
const KIND_EXAMPLES: Readonly<Record<KeySpec['kind'], string>> = {
  number: '1',
  percent: '50',
  degrees: '0',
  colour: 'FFFFFF',
  flag: '1',
  integer: '1',
  path: 'file',
  choice: '',
};

/** A key's example line: the key and a value (its default where it has one). */
export function keyExample(spec: KeySpec): string {
  const value = EXAMPLE_VALUES[spec.key] ?? spec.defaultText ?? (spec.kind === 'choice' ? (spec.choices?.[0] ?? '') : KIND_EXAMPLES[spec.kind]);
  return `${spec.key} ${value}`.trimEnd();
}

/** A block's example: the block with the keys of `EXAMPLE_KEYS`, indented by two spaces. */
export function blockExample(block: BlockName): string {
  const lines = EXAMPLE_KEYS[block].map((key) => keySpec(block, key)).filter((spec): spec is KeySpec => spec !== undefined);
  return `${block} {\n${lines.map((spec) => `  ${keyExample(spec)}`).join('\n')}\n}`;
}

