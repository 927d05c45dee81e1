/**
 * How the benches time a piece of work and pair two builds: one definition of each, so every
 * bench counts CPU time and alternates its sides the same way.
 */

/**
 * Runs `work` once; returns what it returned, the wall-clock milliseconds and this process's CPU
 * milliseconds (user + system) it took. CPU time is the steadier figure on a machine shared with
 * other work: wall time counts the waits for a core.
 */
export function timed<T>(work: () => T): { value: T; wallMs: number; cpuMs: number } {
  const cpu = process.cpuUsage();
  const started = performance.now();
  const value = work();
  const wallMs = performance.now() - started;
  const used = process.cpuUsage(cpu);
  return { value, wallMs, cpuMs: (used.user + used.system) / 1000 };
}

/**
 * The order of a paired bench's runs in round `round`: `sides` as given in even rounds, reversed
 * in odd ones, so that neither side always runs first (after the other's warm caches, or into a
 * load the other started).
 */
export function roundOrder<T>(round: number, sides: readonly T[]): readonly T[] {
  return round % 2 === 0 ? sides : [...sides].reverse();
}
