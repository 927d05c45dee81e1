import { parse, compile } from '../src/scene-lang/index.ts';
import { packScene } from '../src/tracer/index.ts';
import { sphereSeriesScene } from './sphere-series.ts';
const big = sphereSeriesScene(100000);
const parsed = parse(big);
for (let i = 0; i < 6; i++) {
  const c1 = process.cpuUsage();
  const r = compile(parsed.ast, big, {});
  const c2 = process.cpuUsage();
  packScene(r.scene!);
  const c3 = process.cpuUsage();
  const ms = (a: NodeJS.CpuUsage, b: NodeJS.CpuUsage) => ((b.user + b.system - a.user - a.system) / 1000).toFixed(0);
  console.log(`compile ${ms(c1, c2)} pack ${ms(c2, c3)} ms cpu`);
}
