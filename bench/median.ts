/** The median of some timings: the middle one once sorted (of an even count, the upper middle). */
export function median(values: readonly number[]): number {
  return [...values].sort((a, b) => a - b)[values.length >> 1];
}
