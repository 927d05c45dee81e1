/**
 * `npx tsx bench/keystroke-profile.ts [--keys N] [--out DIR] [--trace-only 1] [--reread 1]`: what the
 * page's main thread runs and allocates while 10-a-second keystrokes are typed into the 100 000 spheres with Live on
 * (this tree's `dist/`, built with `npx vite build` first). Records a CDP trace (main thread, GC
 * events), a CPU profile and a sampling heap profile of the page over the typing, and prints the
 * main thread's busiest functions by self time, the allocating functions by bytes, and each
 * garbage collection with its kind and length.
 */

import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { launchChromium } from '../scripts/support/chromium.ts';
import { openApp } from '../scripts/support/app-page.ts';
import { startPreview } from '../scripts/support/preview-server.ts';
import { openForTyping } from './interactive.ts';
import { sphereSeriesScene } from './sphere-series.ts';
import { argumentTaker } from './bench-args.ts';

const { option } = argumentTaker(process.argv.slice(2));
const keyCount = Number(option('--keys') ?? 30);
const out = resolve(option('--out') ?? '/tmp/keystroke-profile');
mkdirSync(out, { recursive: true });
const reread = option('--reread') !== undefined;
/** Whether the CPU and heap are sampled too (they slow the page: the trace alone times it better). */
const sampling = option('--trace-only') === undefined;
const SPHERES = 100_000;
if (reread) {
  printAll(JSON.parse(readFileSync(join(out, 'cpu.cpuprofile'), 'utf8')), JSON.parse(readFileSync(join(out, 'heap.heapprofile'), 'utf8')).head, JSON.parse(readFileSync(join(out, 'trace.json'), 'utf8')).traceEvents);
  process.exit(0);
}
// Served from the build, as bench/browser.ts serves the series.
const served = join(import.meta.dirname, '..', 'dist', 'bench-scenes', 'series');
mkdirSync(served, { recursive: true });
writeFileSync(join(served, `spheres-${SPHERES}.rt`), sphereSeriesScene(SPHERES));
const server = await startPreview();
const browser = await launchChromium();
try {
  const page = await openApp(browser, server.url, 'welcome');
  await openForTyping(page, `url=/bench-scenes/series/spheres-${SPHERES}.rt`);
  await page.waitForTimeout(1000);

  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
  await cdp.send('HeapProfiler.enable');
  const traceEvents: unknown[] = [];
  cdp.on('Tracing.dataCollected', (data: { value: unknown[] }) => traceEvents.push(...data.value));
  const traced = new Promise<void>((done) => cdp.once('Tracing.tracingComplete', () => done()));
  await cdp.send('Tracing.start', {
    categories: 'devtools.timeline,v8,v8.execute,disabled-by-default-v8.gc,disabled-by-default-devtools.timeline,blink.user_timing',
    transferMode: 'ReportEvents',
  });
  if (sampling) {
    await cdp.send('HeapProfiler.startSampling', { samplingInterval: 4096, includeObjectsCollectedByMajorGC: true, includeObjectsCollectedByMinorGC: true });
    await cdp.send('Profiler.start');
  }
  for (let i = 0; i < keyCount; i++) {
    const at = Date.now();
    await page.keyboard.type('1');
    await page.waitForTimeout(Math.max(0, 100 - (Date.now() - at)));
  }
  await page.waitForTimeout(2500);
  const profile = sampling ? ((await cdp.send('Profiler.stop')) as { profile: CpuProfile }).profile : { nodes: [], samples: [], timeDeltas: [] };
  const heap = sampling ? ((await cdp.send('HeapProfiler.stopSampling')) as { profile: { head: HeapNode } }).profile : { head: { callFrame: { functionName: '', url: '', lineNumber: 0 }, selfSize: 0, children: [] } };
  await cdp.send('Tracing.end');
  await traced;
  writeFileSync(join(out, 'cpu.cpuprofile'), JSON.stringify(profile));
  writeFileSync(join(out, 'heap.heapprofile'), JSON.stringify(heap));
  writeFileSync(join(out, 'trace.json'), JSON.stringify({ traceEvents }));
  printAll(profile, heap.head, traceEvents as TraceEvent[]);
} finally {
  await browser.close();
  await server.close();
}

interface CallFrame { functionName: string; url: string; lineNumber: number }
interface CpuProfile { nodes: { id: number; callFrame: CallFrame }[]; samples: number[]; timeDeltas: number[] }
interface HeapNode { callFrame: CallFrame; selfSize: number; children: HeapNode[] }
interface TraceEvent { name: string; ph: string; ts: number; dur?: number; tid: number; pid: number; args?: Record<string, unknown> }

function where(f: CallFrame): string {
  return `${f.functionName || '(anonymous)'} ${f.url.replace(/^.*\//, '')}:${f.lineNumber + 1}`;
}

function printAll(profile: CpuProfile, heap: HeapNode, events: TraceEvent[]): void {
  printCpu(profile);
  printHeap(heap);
  printGc(events);
}

function printCpu(profile: CpuProfile): void {
  const frameOf = new Map(profile.nodes.map((n) => [n.id, n.callFrame]));
  const self = new Map<string, number>();
  for (let i = 0; i < profile.samples.length; i++) {
    const key = where(frameOf.get(profile.samples[i])!);
    self.set(key, (self.get(key) ?? 0) + (profile.timeDeltas[i] ?? 0) / 1000);
  }
  console.log(`main thread self time over ${keyCount} keys (ms):`);
  for (const [key, ms] of [...self].sort((a, b) => b[1] - a[1]).slice(0, 40)) console.log(`${ms.toFixed(1).padStart(9)}  ${key}`);
}

function printHeap(head: HeapNode): void {
  const bytes = new Map<string, number>();
  const visit = (node: HeapNode, stack: string) => {
    const key = `${where(node.callFrame)} ← ${stack}`;
    if (node.selfSize) bytes.set(key, (bytes.get(key) ?? 0) + node.selfSize);
    for (const child of node.children) visit(child, where(node.callFrame));
  };
  visit(head, '');
  const total = [...bytes.values()].reduce((a, b) => a + b, 0);
  console.log(`\nsampled allocations still or once live, ${(total / 1e6).toFixed(1)} MB; largest by function ← caller:`);
  for (const [key, size] of [...bytes].sort((a, b) => b[1] - a[1]).slice(0, 30)) console.log(`${(size / 1e3).toFixed(0).padStart(9)} kB  ${key}`);
}

/**
 * The page's main thread's collections: the count, total and longest of each kind, then each
 * full mark-compact's start with its reason and the heap and "global" (heap, embedder and
 * external memory) consumed against their limits, and each one's finishing pause.
 */
function printGc(events: TraceEvent[]): void {
  const main = events.find((e) => e.name === 'thread_name' && e.args?.name === 'CrRendererMain')?.tid;
  const onMain = events.filter((e) => e.tid === main && e.ph === 'X');
  const kinds = ['MinorGC', 'MajorGC', 'V8.GC_MC_INCREMENTAL', 'V8.GCIncrementalMarkingStart'];
  console.log(`\ngarbage collection on the page's main thread:`);
  for (const kind of kinds) {
    const durations = onMain.filter((e) => e.name === kind).map((e) => (e.dur ?? 0) / 1000);
    if (durations.length === 0) continue;
    const total = durations.reduce((a, b) => a + b, 0);
    console.log(`${kind.padEnd(30)} ${String(durations.length).padStart(4)}×  total ${total.toFixed(1).padStart(7)} ms  longest ${Math.max(...durations).toFixed(1)}`);
  }
  const t0 = Math.min(...onMain.map((e) => e.ts));
  const mb = (bytes: unknown) => `${(Number(bytes) / 1e6).toFixed(0)} MB`;
  for (const e of onMain.filter((e) => e.name === 'V8.GCIncrementalMarkingStart' || e.name === 'MajorGC')) {
    const at = `${((e.ts - t0) / 1000).toFixed(0).padStart(6)} ms`;
    const start = e.args?.value as Record<string, unknown> | undefined;
    if (start) console.log(`${at}  marking starts: ${start.reason}; heap ${mb(start.old_gen_consumed_bytes)} of ${mb(start.old_gen_allocation_limit)}, global ${mb(start.global_consumed_bytes)} of ${mb(start.global_allocation_limit)}`);
    else console.log(`${at}  MajorGC ${((e.dur ?? 0) / 1000).toFixed(1)} ms (${(e.args as { type?: string } | undefined)?.type})`);
  }
}
