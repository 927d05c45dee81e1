/**
 * The time a render has left, as the status line shows it. The rate is measured from the first
 * painted samples on (so compiling, packing and starting the workers do not count as tracing),
 * and nothing is shown until enough samples and time have gone by for the rate to mean something:
 * the first passes trace a few hundred samples in a few milliseconds, and a figure taken from them
 * was off by a factor of five.
 */

/** The least share of a render's samples, and the least time, to measure the rate over. */
const MIN_SHARE = 0.02;
const MIN_MS = 300;

export class TimeLeft {
  private startedAt = NaN;
  private startSamples = 0;

  /** Milliseconds left at `now`, after `samplesDone` of `samplesTotal`; null while too early to tell. */
  estimate(samplesDone: number, samplesTotal: number, now: number): number | null {
    if (samplesDone <= 0 || samplesTotal <= 0) return null;
    if (Number.isNaN(this.startedAt)) {
      this.startedAt = now;
      this.startSamples = samplesDone;
      return null;
    }
    const measuredMs = now - this.startedAt;
    const measuredSamples = samplesDone - this.startSamples;
    if (measuredMs < MIN_MS || measuredSamples < MIN_SHARE * samplesTotal) return null;
    return ((samplesTotal - samplesDone) * measuredMs) / measuredSamples;
  }
}

/**
 * A pass by its squares: `32×32 squares`, …, `single pixels` (a number alone read like "the first
 * pass"); the adaptive refine pass is `refining edges`.
 */
export function passName(squareSize: number | 'refine'): string {
  if (squareSize === 'refine') return 'refining edges';
  return squareSize === 1 ? 'single pixels' : `${squareSize}×${squareSize} squares`;
}
