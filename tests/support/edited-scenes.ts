/**
 * A generated scene edited one item at a time, as an editor would: every field is written at a
 * fixed width, so an edit leaves the text outside its block where it was, and the next syntax tree
 * keeps the previous tree's `Block` objects for every block the edit did not touch (what an
 * incremental parse guarantees), with the edited block from a parse of the new text.
 */

import { parse, type Block, type SceneAst } from '../../src/scene-lang/index.ts';

/** Portals pair up, so the generated ones are a fixed pair; items may still carry a portal_id. */
const SHAPES = ['sphere', 'plane', 'cylinder', 'cone'] as const;

interface ItemModel {
  shape: (typeof SHAPES)[number] | 'portal';
  coords: [number, number, number];
  rot: [number, number, number];
  radius: number;
  colour: number;
  reflect: number;
  opacity: number;
  /** 0 for none (`group_id` left out); group 3 has no group block. */
  group: number;
  /** 0 leaves `portal_id` out (a comment of its width). */
  portal: number;
  /** 1 names the loaded texture `a.png`; with cut 1 and its colour key, a texel colour is cut. */
  textured: number;
  cut: number;
  limited: number;
}

const fixed = (n: number, width: number) => n.toFixed(2).padStart(width);

function itemText(item: ItemModel): string {
  const lines = [
    `  type ${item.shape.padEnd(8)}`,
    `  coords ${fixed(item.coords[0], 8)} ${fixed(item.coords[1], 8)} ${fixed(item.coords[2], 8)}`,
    `  rot ${fixed(item.rot[0], 7)} ${fixed(item.rot[1], 7)} ${fixed(item.rot[2], 7)}`,
    `  radius ${fixed(item.radius, 6)}`,
    `  color ${item.colour.toString(16).padStart(6, '0')}`,
    `  reflect ${fixed(item.reflect, 6)}`,
    `  opacity ${fixed(item.opacity, 6)}`,
    `  ${item.group ? 'group_id' : '# oup_id'} ${item.group}`,
    `  ${item.portal ? 'portal_id' : '# rtal_id'} ${Math.max(1, item.portal)}`,
    `  ${item.textured ? 'tex' : '# t'} a.png`,
    `  ${item.textured || item.cut ? 'tex_cut' : '# x_cut'} ${item.cut}`,
    `  ${item.textured ? 'tex_color_cut' : '# x_color_cut'} ff0000`,
    `  limits ${item.limited ? '-1 1 -1 1 -1 1' : ' 0 0  0 0  0 0'}`,
  ];
  return `item {\n${lines.join('\n')}\n}`;
}

/** A scene of items, lights and groups, its text, its tree, and what an edit changes. */
export class EditedScene {
  text: string;
  ast: SceneAst;
  private readonly items: ItemModel[];
  private readonly head: string[];
  private readonly tail: string[];

  constructor(
    private readonly random: () => number,
    count: number,
  ) {
    this.items = Array.from({ length: count }, () => this.randomItem());
    // One pair of portals, which edits move and recolour but never unpair.
    for (const at of [0, 1]) this.items[at] = { ...this.items[at], shape: 'portal', portal: 9, group: 0 };
    this.head = ['global {\n  max_reflect 4\n}', 'eye {\n  coords -300 0 50\n}', 'light {\n  coords -200 100 300\n}'];
    this.tail = [
      'group {\n  id 1\n  coords 10 0 0\n  rot 0 0 30\n}',
      'group {\n  id 1\n  coords 0 40 5\n  size_mul 2\n}',
      'group {\n  id 2\n  rot 45 0 0\n}',
    ];
    this.text = this.write();
    this.ast = parse(this.text).ast;
  }

  private pick<T>(choices: readonly T[]): T {
    return choices[Math.floor(this.random() * choices.length)];
  }

  private randomItem(): ItemModel {
    const r = this.random;
    const coordinate = () => Math.round((r() * 400 - 200) * 100) / 100;
    return {
      shape: r() < 0.75 ? 'sphere' : this.pick(SHAPES),
      coords: [coordinate(), coordinate(), coordinate()],
      rot: r() < 0.7 ? [0, 0, 0] : [Math.round(r() * 360), Math.round(r() * 90), Math.round(r() * 180)],
      radius: 1 + Math.round(r() * 500) / 100,
      colour: Math.floor(r() * 0x1000000),
      reflect: r() < 0.7 ? 0 : Math.round(r() * 100),
      opacity: r() < 0.8 ? 100 : Math.round(r() * 100),
      group: r() < 0.8 ? 0 : this.pick([1, 2, 3]),
      portal: r() < 0.1 ? this.pick([1, 2]) : 0,
      textured: r() < 0.1 ? 1 : 0,
      cut: r() < 0.5 ? 1 : 0,
      limited: r() < 0.1 ? 1 : 0,
    };
  }

  private write(): string {
    return [...this.head, ...this.items.map(itemText), ...this.tail].join('\n') + '\n';
  }

  /** The block index of item i in the tree. */
  private blockOf(item: number): number {
    return this.head.length + item;
  }

  /**
   * Changes one field of one item (`kind`, or a random one) and returns the index of its block;
   * the tree keeps every other block's object.
   */
  edit(kind?: 'colour' | 'move' | 'radius' | 'any'): number {
    const item = Math.floor(this.random() * this.items.length);
    const model = this.items[item];
    const r = this.random;
    const what = kind === 'colour' ? 0 : kind === 'move' ? 1 : kind === 'radius' ? 2 : Math.floor(r() * 9);
    switch (what) {
      case 0: model.colour = Math.floor(r() * 0x1000000); break;
      case 1: model.coords[Math.floor(r() * 3)] = Math.round((r() * 400 - 200) * 100) / 100; break;
      case 2: model.radius = 1 + Math.round(r() * 500) / 100; break;
      case 3: model.reflect = Math.round(r() * 100); break;
      case 4: if (model.shape !== 'portal') model.shape = this.pick(SHAPES); break;
      case 5: if (model.shape !== 'portal') model.group = this.pick([0, 1, 2, 3]); break;
      case 6: if (model.shape !== 'portal') model.portal = this.pick([0, 1, 2]); break;
      case 7: model.rot = [Math.round(r() * 360), 0, Math.round(r() * 180)]; break;
      default: model.textured = 1 - model.textured; model.cut = this.pick([0, 1]); break;
    }
    this.text = this.write();
    const fresh = parse(this.text).ast;
    const index = this.blockOf(item);
    const blocks: Block[] = [...this.ast.blocks];
    blocks[index] = fresh.blocks[index];
    this.ast = { blocks };
    return index;
  }
}
