import { describe, expect, it } from 'vitest';
import { RenderEstimator, modelledRaysPerSample, type RateStore } from '../../src/app/render-estimate.ts';
import { renderCostFacts, type RenderCostFacts } from '../../src/tracer/index.ts';
import { buildClean } from '../support/scenes.ts';

const memoryStore = (): RateStore & { values: Map<string, string> } => {
  const values = new Map<string, string>();
  return { values, getItem: (key) => values.get(key) ?? null, setItem: (key, value) => void values.set(key, value) };
};

/** Facts of a scene of point lights (one shadow ray each per hit) unless `over` says otherwise. */
const shape = (over: Partial<RenderCostFacts> = {}): RenderCostFacts => {
  const lights = over.lights ?? 1;
  return { samples: 640 * 480, cameraRaysPerSample: 1, lights, shadowRaysPerHit: lights, maxBounces: 10, bounces: false, refracts: false, ...over };
};

describe('the estimate of a render', () => {
  it('models rays per sample from random rays, lights and bounces', () => {
    expect(modelledRaysPerSample(shape())).toBe(2);
    expect(modelledRaysPerSample(shape({ lights: 3 }))).toBe(4);
    expect(modelledRaysPerSample(shape({ lights: 2, bounces: true }))).toBe(6);
    expect(modelledRaysPerSample(shape({ bounces: true, maxBounces: 0 }))).toBe(2);
    expect(modelledRaysPerSample(shape({ cameraRaysPerSample: 5 }))).toBe(10);
  });

  it('counts a disc light’s samples as its shadow rays, and two secondary rays where items refract', () => {
    // A point light and a disc light of 16 samples: 17 shadow rays per hit.
    expect(modelledRaysPerSample(shape({ lights: 2, shadowRaysPerHit: 17 }))).toBe(18);
    expect(modelledRaysPerSample(shape({ lights: 2, shadowRaysPerHit: 17, bounces: true }))).toBe(36);
    expect(modelledRaysPerSample(shape({ bounces: true, refracts: true }))).toBe(6);
  });

  it('reads the facts from a packed scene', () => {
    const { packed } = buildClean(
      'global {\n width 20\n height 10\n}\nlight {\n coords 0 0 9\n}\nlight {\n coords 0 0 9\n size 5\n samples 16\n}\n' +
        'item {\n type sphere\n opacity 50\n refract_index 1.5\n}\n',
    );
    expect(renderCostFacts(packed)).toEqual({ samples: 200, cameraRaysPerSample: 1, lights: 2, shadowRaysPerHit: 17, maxBounces: 10, bounces: true, refracts: true });
    const plain = renderCostFacts(buildClean('light {\n coords 0 0 9\n}\nitem {\n type sphere\n opacity 50\n}\n').packed);
    expect([plain.shadowRaysPerHit, plain.bounces, plain.refracts]).toEqual([1, true, false]);
  });

  it('uses the rate this machine last measured, kept across pages', () => {
    const store = memoryStore();
    new RenderEstimator(store).record('a', 1_000_000, 3_000_000, 1000); // 3 M rays/s
    const fresh = new RenderEstimator(store);
    // 307,200 samples × 2 rays at 3 M rays/s.
    expect(fresh.estimateMs('b', shape())).toBeCloseTo((640 * 480 * 2 * 1000) / 3e6, 6);
  });

  it('uses the same scene’s last render per sample when there is one', () => {
    const estimator = new RenderEstimator(memoryStore());
    estimator.record('scene', 100_000, 500_000, 2000); // 20 µs per sample
    expect(estimator.estimateMs('scene', shape({ samples: 400_000 }))).toBeCloseTo(8000, 6);
  });

  it('does not learn a rate from a tiny render, nor break when storage refuses', () => {
    const store = memoryStore();
    const estimator = new RenderEstimator(store);
    estimator.record('tiny', 100, 300, 5);
    expect(store.values.size).toBe(0);
    const refusing = new RenderEstimator({ getItem: () => { throw new Error('blocked'); }, setItem: () => { throw new Error('blocked'); } });
    refusing.record('x', 1e6, 2e6, 1000);
    expect(refusing.estimateMs('y', shape())).toBeGreaterThan(0);
  });
});
