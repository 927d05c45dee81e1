/**
 * Bench-only AssemblyScript (compiled by bench/kernel.ts at run time, never committed as wasm):
 * the kernel's own nearest-hit searches over the unbounded items, driven over a batch of rays,
 * so that the benchmark times exactly the code the kernel runs. Rays are 6 f64 each (origin, unit
 * direction); each result is 2 f64: the nearest root (or −1) and the item's index (or −1).
 */

import { ITEM_BYTES, items } from '../../src/tracer/kernel/assembly/bound-scene';
import { nearestUnbounded, nearestUnboundedOneByOne } from '../../src/tracer/kernel/assembly/search';
import * as query from '../../src/tracer/kernel/assembly/query';

export { bind } from '../../src/tracer/kernel/assembly/bound-scene';

// @ts-ignore: decorator
@inline function setRay(ray: usize): void {
  query.rayOX = load<f64>(ray);
  query.rayOY = load<f64>(ray, 8);
  query.rayOZ = load<f64>(ray, 16);
  query.rayDX = load<f64>(ray, 24);
  query.rayDY = load<f64>(ray, 32);
  query.rayDZ = load<f64>(ray, 40);
  query.limitT = Infinity;
  query.limitItem = 0;
}

// @ts-ignore: decorator
@inline function storeResult(out: usize): void {
  const at = query.limitItem;
  store<f64>(out, at == 0 ? -1 : query.limitT);
  store<f64>(out, at == 0 ? -1 : <f64>((at - items) / ITEM_BYTES), 8);
}

/** The scalar kernel: every unbounded item by `intersect`, one after another. */
export function nearestOneByOne(rays: usize, count: i32, out: usize): void {
  for (let i = 0; i < count; i++) {
    setRay(rays + (<usize>i * 48));
    nearestUnboundedOneByOne();
    storeResult(out + (<usize>i << 4));
  }
}

/** The SIMD kernel: the pairs two items at a time (f64x2), the rest one by one. */
export function nearestPaired(rays: usize, count: i32, out: usize): void {
  for (let i = 0; i < count; i++) {
    setRay(rays + (<usize>i * 48));
    nearestUnbounded();
    storeResult(out + (<usize>i << 4));
  }
}
