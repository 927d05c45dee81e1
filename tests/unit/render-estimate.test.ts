import { describe, expect, it } from 'vitest';
import { RenderEstimator, modelledRaysPerSample, type RateStore } from '../../src/app/render-estimate.ts';
import { renderCostFacts, setSamplesPerPixel, type RenderCostFacts } from '../../src/tracer/index.ts';
import { HEADER_FIELDS, Header, IntegratorTag } from '../../src/tracer/layout.ts';
import { buildClean } from '../support/scenes.ts';

const memoryStore = (): RateStore & { values: Map<string, string> } => {
  const values = new Map<string, string>();
  return { values, getItem: (key) => values.get(key) ?? null, setItem: (key, value) => void values.set(key, value) };
};

/** Facts of a scene of point lights (one shadow ray each per hit) unless `over` says otherwise. */
const shape = (over: Partial<RenderCostFacts> = {}): RenderCostFacts => {
  const lights = over.lights ?? 1;
  return { samples: 640 * 480, pathBounces: null, cameraRaysPerSample: 1, lights, shadowRaysPerHit: lights, maxBounces: 10, bounces: false, refracts: false, ...over };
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
    expect(renderCostFacts(packed)).toEqual({ samples: 200, pathBounces: null, cameraRaysPerSample: 1, lights: 2, shadowRaysPerHit: 17, maxBounces: 10, bounces: true, refracts: true });
    const plain = renderCostFacts(buildClean('light {\n coords 0 0 9\n}\nitem {\n type sphere\n opacity 50\n}\n').packed);
    expect([plain.shadowRaysPerHit, plain.bounces, plain.refracts]).toEqual([1, true, false]);
  });

  it('counts a path traced render\'s samples per pixel, and models its rays per sample from its bounces', () => {
    const { packed } = buildClean('global {\n width 20\n height 10\n}\nlight {\n coords 0 0 9\n}\nitem {\n type sphere\n}\n');
    const header = new Float64Array(packed.buffer, packed.byteOffset, HEADER_FIELDS);
    header[Header.Integrator] = IntegratorTag.Path;
    header[Header.PathBounces] = 8;
    setSamplesPerPixel(packed, 64);
    const facts = renderCostFacts(packed);
    expect([facts.samples, facts.pathBounces, facts.cameraRaysPerSample]).toEqual([200 * 64, 8, 1]);
    // A continuation and a shadow ray per event, over the typical 4 of its 8 bounces and the camera ray's.
    expect(modelledRaysPerSample(facts)).toBe(10);
    expect(modelledRaysPerSample({ ...facts, pathBounces: 1 })).toBe(4);
    // Twice the samples per pixel, twice the estimate.
    const estimator = new RenderEstimator(memoryStore());
    const at64 = estimator.estimateMs('s', facts);
    setSamplesPerPixel(packed, 128);
    expect(estimator.estimateMs('s', renderCostFacts(packed))).toBeCloseTo(2 * at64, 6);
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
