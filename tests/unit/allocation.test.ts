/**
 * Per-ray code allocates nothing: in a child process with a young generation of 1 MB, tracing ten
 * times as many rays must not cause more garbage collections. (A tracer that allocated even one
 * 16-byte number per ray would fill that generation every 60 000 rays: hundreds of collections
 * over the million rays traced here.) Every engine: the kernel's WebAssembly builds (which cannot
 * allocate on the JavaScript heap while tracing, but would show a host call that did), and `js`,
 * wasm2js's JavaScript, where V8 would box a double kept in a closure variable (hence the globals
 * in typed arrays, scripts/build-kernel.mjs) or passed to or returned from a function it does not
 * inline (hence the kernel's per-ray functions take and give their doubles through globals).
 */

import { execFile } from 'node:child_process';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';
import { sampleCount } from '../../src/tracer/index.ts';
import { REPO_ROOT } from '../support/shared.ts';

const run = promisify(execFile);
const PROBE = join(REPO_ROOT, 'tests/support/allocation-probe.ts');
const ENGINES = ['simd', 'scalar', 'js'];
const SAMPLES_PER_TILE = sampleCount({ pass: 5, x0: 0, y0: 0, x1: 64, y1: 64 });

describe('per-ray allocation', () => {
  it.each(ENGINES)('%s: garbage does not grow with the number of rays traced', async (engine) => {
    const { stdout } = await run(process.execPath, ['--max-semi-space-size=1', '--import', 'tsx', PROBE, engine], { cwd: REPO_ROOT });
    const { few, many, camera, secondary } = JSON.parse(stdout.trim().split('\n').pop()!);
    expect(camera).toBe(110 * SAMPLES_PER_TILE);
    expect(secondary).toBeGreaterThan(camera);
    // 100 tiles is ~300 000 camera rays and over a million in all; allow the odd collection from
    // per-tile work (the tile's ray counts), never one that scales with the rays.
    expect(many).toBeLessThanOrEqual(few + 2);
  });

  it.each(ENGINES)('%s: the adaptive refine pass allocates nothing per ray either', async (engine) => {
    const { stdout } = await run(process.execPath, ['--max-semi-space-size=1', '--import', 'tsx', PROBE, engine, 'adaptive'], { cwd: REPO_ROOT });
    const { few, many, camera } = JSON.parse(stdout.trim().split('\n').pop()!);
    // Each refine tile retraces its 64×64 centre rays and a border (65×65 at the corner), and
    // 2×2 more rays for each pixel it refines: some are.
    expect(camera).toBeGreaterThan(110 * 65 * 65);
    expect(many).toBeLessThanOrEqual(few + 2);
  });

  it.each(ENGINES)('%s: path tiles allocate nothing per ray either', async (engine) => {
    const { stdout } = await run(process.execPath, ['--max-semi-space-size=1', '--import', 'tsx', PROBE, engine, 'path'], { cwd: REPO_ROOT });
    const { few, many, camera, secondary } = JSON.parse(stdout.trim().split('\n').pop()!);
    // One sample of each of the tile's 64×64 pixels per call.
    expect(camera).toBe(110 * 64 * 64);
    expect(secondary).toBeGreaterThan(camera);
    expect(many).toBeLessThanOrEqual(few + 2);
  });
});
