import { describe, expect, it } from 'vitest';
import { KernelProbe, packScene, renderSamples } from '../../src/tracer/index.ts';
import { buildBvh } from '../../src/tracer/pack/scene-bvh.ts';
import { MAX_BVH_DEPTH, NODE_STRIDE, NodeField } from '../../src/tracer/layout.ts';
import { sceneViews } from '../../src/tracer/pack/packed-scene.ts';
import type { Scene } from '../../src/scene-lang/index.ts';
import { buildClean } from '../support/scenes.ts';

/** The same scene with every item tested linearly, as if it had no hierarchy. */
const withoutBvh = (scene: Scene) => packScene(scene, { hierarchy: false });

function seeded(seed: number) {
  let state = seed;
  return () => {
    state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
    return state / 2 ** 32;
  };
}

describe('the bounding volume hierarchy', () => {
  it('holds bounded items in its leaves and lists unbounded ones apart', () => {
    const { packed } = buildClean(
      'item {\n type plane\n}\nitem {\n type sphere\n}\nitem {\n type cylinder\n}\n' +
        'item {\n type cylinder\n limits 0 0 0 0 -1 1\n}\nitem {\n type cone\n limits 0 0 0 0 0 2\n}\n' +
        'item {\n type plane\n limits -1 1 -1 1 0 0\n}\nitem {\n type portal\n portal_id 1\n}\nitem {\n type portal\n portal_id 1\n}\n',
    );
    const views = sceneViews(packed);
    expect(Array.from(views.unbounded)).toEqual([0, 2]);
    expect(Array.from(views.leaves).sort()).toEqual([1, 3, 4, 5, 6, 7]);
  });

  it('finds the same nearest hit as testing every item, for random rays among many shapes', () => {
    const random = seeded(99);
    let text = 'item {\n type plane\n coords 0 0 -60\n}\n';
    const shapes = ['sphere', 'cylinder\n limits 0 0 0 0 -3 3', 'cone\n limits 0 0 0 0 1 4', 'plane\n limits -4 4 -2 2 0 0'];
    for (let i = 0; i < 300; i++) {
      const at = () => (random() * 100 - 50).toFixed(3);
      const angle = () => (random() * 360).toFixed(1);
      text += `item {\n type ${shapes[i % shapes.length]}\n radius ${(1 + random() * 3).toFixed(2)}\n coords ${at()} ${at()} ${at()}\n rot ${angle()} ${angle()} ${angle()}\n}\n`;
    }
    text += 'item {\n type sphere\n radius 1\n group_id 1\n}\ngroup {\n id 1\n coords 5 5 5\n size_mul 4\n}\n';
    const { scene, packed } = buildClean(text);
    expect(sceneViews(packed).leaves.length).toBeGreaterThan(290);
    const fast = new KernelProbe(packed);
    const brute = new KernelProbe(withoutBvh(scene));
    let hits = 0;
    for (let i = 0; i < 3000; i++) {
      const o = [random() * 160 - 80, random() * 160 - 80, random() * 160 - 80];
      const d = [random() - 0.5, random() - 0.5, random() - 0.5];
      const length = Math.hypot(d[0], d[1], d[2]);
      const a = fast.probe(o[0], o[1], o[2], d[0] / length, d[1] / length, d[2] / length);
      const b = brute.probe(o[0], o[1], o[2], d[0] / length, d[1] / length, d[2] / length);
      expect(a).toEqual(b);
      if (a) hits++;
    }
    expect(hits).toBeGreaterThan(1000);
  });

  it('renders the same image as testing every item, shadows and reflections included', () => {
    const random = seeded(7);
    let text = 'global {\n width 96\n height 64\n}\neye {\n coords -150 0 30\n}\nlight {\n coords -50 60 120\n}\n' +
      'item {\n type plane\n coords 0 0 -20\n reflect 30\n checkerboard 15\n}\n';
    for (let i = 0; i < 120; i++) {
      text += `item {\n type sphere\n radius ${(2 + random() * 6).toFixed(2)}\n coords ${(random() * 200).toFixed(2)} ${(random() * 160 - 80).toFixed(2)} ${(random() * 40 - 15).toFixed(2)}\n reflect ${i % 3 === 0 ? 40 : 0}\n}\n`;
    }
    const { scene, packed } = buildClean(text);
    expect(renderSamples(packed).image.samples).toEqual(renderSamples(withoutBvh(scene)).image.samples);
  });
});

/**
 * The hierarchy by its definition, slowly: at each node the items are sorted by centre on the axis
 * where the centres spread most (ties by index), split at the middle, and boxed by a scan.
 */
function referenceBvh(boxes: (number[] | null)[]): { nodes: number[]; leaves: number[]; unbounded: number[] } {
  const nodes: number[] = [];
  const leaves: number[] = [];
  const centre = (i: number, axis: number) => (boxes[i]![axis] + boxes[i]![axis + 3]) / 2;
  const build = (members: number[], depth: number) => {
    const at = nodes.length;
    nodes.push(...[0, 1, 2].map((k) => Math.min(...members.map((i) => boxes[i]![k]))));
    nodes.push(...[3, 4, 5].map((k) => Math.max(...members.map((i) => boxes[i]![k]))), 0, 0);
    if (members.length <= 4 || depth >= MAX_BVH_DEPTH - 2) {
      nodes[at + 6] = leaves.length;
      nodes[at + 7] = members.length;
      leaves.push(...[...members].sort((a, b) => a - b));
      return;
    }
    const spread = [0, 1, 2].map((axis) => {
      const values = members.map((i) => centre(i, axis));
      return Math.max(...values) - Math.min(...values);
    });
    const axis = spread[0] >= spread[1] && spread[0] >= spread[2] ? 0 : spread[1] >= spread[2] ? 1 : 2;
    const sorted = [...members].sort((a, b) => centre(a, axis) - centre(b, axis) || a - b);
    const half = members.length >> 1;
    nodes[at + 7] = -1 - axis;
    build(sorted.slice(0, half), depth + 1);
    nodes[at + 6] = nodes.length / NODE_STRIDE;
    build(sorted.slice(half), depth + 1);
  };
  const bounded = boxes.flatMap((box, i) => (box ? [i] : []));
  if (bounded.length > 0) build(bounded, 0);
  return { nodes, leaves, unbounded: boxes.flatMap((box, i) => (box ? [] : [i])) };
}

describe('the hierarchy builder', () => {
  it('builds the hierarchy its definition gives, node for node, ties and all', () => {
    const random = seeded(5);
    for (const count of [1, 5, 9, 100, 1500, 4000]) {
      // Boxes on a coarse grid, so that many centres tie on an axis; a few items are unbounded.
      const boxes = Array.from({ length: count }, () => {
        if (random() < 0.05) return null;
        const at = [0, 1, 2].map(() => Math.floor(random() * 8) * 10);
        const size = [0, 1, 2].map(() => 1 + Math.floor(random() * 3));
        return [...at.map((c, k) => c - size[k]), ...at.map((c, k) => c + size[k])];
      });
      const built = buildBvh(count, (i, out) => {
        const box = boxes[i];
        if (box) out.set(box);
        return box !== null;
      });
      const expected = referenceBvh(boxes);
      expect(Array.from(built.nodes)).toEqual(expected.nodes);
      expect(Array.from(built.leaves)).toEqual(expected.leaves);
      expect(Array.from(built.unbounded)).toEqual(expected.unbounded);
    }
  });
});

describe('the hierarchy builder, given boxes of infinite extent both ways', () => {
  it('still holds every bounded item in one leaf (their centres are NaN, which no sort orders)', () => {
    const count = 300;
    const built = buildBvh(count, (i, out) => {
      const wide = i % 7 === 0;
      for (let k = 0; k < 3; k++) {
        out[k] = wide ? -Infinity : i + k;
        out[k + 3] = wide ? Infinity : i + k + 1;
      }
      return i % 11 !== 0;
    });
    const bounded = Array.from({ length: count }, (_, i) => i).filter((i) => i % 11 !== 0);
    expect(Array.from(built.leaves).sort((a, b) => a - b)).toEqual(bounded);
    expect(built.nodes[NodeField.Min]).toBe(-Infinity);
  });
});
