// The POV-Ray comparison's SDL writer (bench/povray.ts), checked without POV-Ray: its camera's
// rays against the rays our tracer really traces, its checker transform against our checker rule,
// and the reading of POV-Ray's statistics. POV-Ray itself is exercised by `npm run bench -- --povray`.
import { mat4 } from 'gl-matrix';
import { describe, expect, it } from 'vitest';
import { checkerWarp, parsePovStats, povCamera, sceneToPov, UnsupportedScene, writePov } from '../../bench/povray.ts';
import { sphereSeriesScene } from '../../bench/sphere-series.ts';
import { buildSceneWith } from '../../src/scene-lang/index.ts';
import { KernelProbe, packForWorkers } from '../../src/tracer/index.ts';

const sceneOf = (text: string) => {
  const built = buildSceneWith(text);
  if (!built.scene) throw new Error(built.diagnostics.map((d) => d.message).join('; '));
  return built.scene;
};

/**
 * POV-Ray 3.7's perspective ray for pixel (i, j) of a W×H image (TracePixel::CreateCameraRay):
 * it moves to the pixel's centre with x += 0.5, y −= 0.5, then takes
 * x0 = x/W − ½, y0 = ((H − 1) − y)/H − ½ and direction + x0·right + y0·up.
 */
function povRay(camera: ReturnType<typeof povCamera>, i: number, j: number, w: number, h: number): number[] {
  const x0 = (i + 0.5) / w - 0.5;
  const y0 = (h - 1 - (j - 0.5)) / h - 0.5;
  return [0, 1, 2].map((k) => camera.direction[k] + x0 * camera.right[k] + y0 * camera.up[k]);
}

const unit = (v: number[]) => {
  const length = Math.hypot(...v);
  return v.map((c) => c / length);
};

describe('POV-Ray SDL writer', () => {
  const scenes = {
    'the sphere series': sphereSeriesScene(10),
    'a turned, long-lens eye on an odd-sized image': 'global {\n width 97\n height 61\n distscreen 700\n}\n' +
      'eye {\n coords 5 -7 30\n rot 10 30 -40\n}\nlight {\n coords 0 0 100\n}\nitem {\n type plane\n}\n',
  };
  for (const [name, text] of Object.entries(scenes)) {
    it(`aims each pixel's ray where our tracer traces buffer corner (i, j): ${name}`, () => {
      const scene = sceneOf(text);
      const camera = povCamera(scene);
      const probe = new KernelProbe(packForWorkers(scene));
      const w = scene.width;
      const h = scene.height;
      const pixels = [[0, 0], [w - 1, 0], [0, h - 1], [w - 1, h - 1], [w >> 1, h >> 1], [17, 5], [3, h - 9]];
      for (const [i, j] of pixels) {
        // The first camera ray of buffer sample (i, j): its corner ray, with the default sampling.
        const ours = probe.firstRay(i, j);
        expect(ours.slice(0, 3)).toEqual([...camera.location]);
        const theirs = unit(povRay(camera, i, j, w, h));
        for (let k = 0; k < 3; k++) expect(theirs[k]).toBeCloseTo(ours[3 + k], 12);
      }
    });
  }

  it('maps the checker pattern so POV-Ray colours each square as we do', () => {
    for (const size of [40, 7, 250]) {
      const w = checkerWarp(size);
      // POV-Ray's 12 numbers are the rows of a row-vector transform: p = P·M.
      const patternToObject = mat4.fromValues(w[0], w[1], w[2], 0, w[3], w[4], w[5], 0, w[6], w[7], w[8], 0, w[9], w[10], w[11], 1);
      const objectToPattern = mat4.invert(mat4.create(), patternToObject)!;
      let seed = 12345;
      const random = () => ((seed = (Math.imul(seed, 1103515245) + 12345) >>> 0) / 2 ** 32 - 0.5) * 2000;
      for (let n = 0; n < 500; n++) {
        const x = random();
        const y = random();
        const u = 250 - y;
        const v = 250 - x;
        const fu = (u / size) % 1 < 0 ? ((u / size) % 1) + 1 : (u / size) % 1;
        const fv = (v / size) % 1 < 0 ? ((v / size) % 1) + 1 : (v / size) % 1;
        // Too near a square's edge, float rounding (and POV-Ray's 1e-3 tolerance) decide: skip.
        if ([fu, fv].some((f) => Math.min(f, Math.abs(f - 0.5), 1 - f) < 1e-3)) continue;
        const oursIsColor2 = fu > 0.5 === fv > 0.5;
        const p = [
          objectToPattern[0] * x + objectToPattern[4] * y + objectToPattern[12],
          objectToPattern[1] * x + objectToPattern[5] * y + objectToPattern[13],
          objectToPattern[2] * x + objectToPattern[6] * y + objectToPattern[14],
        ];
        // POV-Ray's checker takes its first colour (written as our color2) where the floors sum even.
        const povIsFirst = (Math.floor(p[0]) + Math.floor(p[1]) + Math.floor(p[2] + 1e-3)) % 2 === 0;
        expect(povIsFirst).toBe(oursIsColor2);
      }
    }
  });

  it('writes one object per drawn item, with the bounce limit as POV-Ray counts it', () => {
    const sdl = sceneToPov(sceneOf(sphereSeriesScene(100)));
    expect(sdl.match(/^sphere \{/gm)).toHaveLength(100);
    expect(sdl.match(/^plane \{/gm)).toHaveLength(1);
    expect(sdl).toContain('max_trace_level 11 adc_bailout 0');
    // Every object is lit from both sides, so a light behind a surface still costs a shadow ray.
    expect(sdl.match(/double_illuminate/g)).toHaveLength(101);
    // A transparent sphere refracts by index 1 + 1e-6, so that POV-Ray counts its pass-through as
    // a level, and has a black twin just inside it that only shadow rays meet.
    const glass = sceneToPov(sceneOf('light {\n coords 0 0 100\n}\nitem {\n type sphere\n radius 10\n opacity 70\n}\n'));
    expect(glass).toContain('transmit 0.3');
    expect(glass).toContain('interior { ior 1.000001 }');
    expect(glass).toMatch(/sphere \{ <0, 0, 0>, 9\.999\d* no_image no_reflection pigment \{ rgb 0 \}/);
  });

  it('refuses what it cannot reproduce rather than write a different scene, and names what it approximates', () => {
    const base = 'light {\n coords 0 0 100\n}\n';
    for (const item of ['type sphere\n pnoise 1', 'type sphere\n limits 0 1 0 0 0 0', 'type sphere\n checkerboard 5']) {
      expect(() => sceneToPov(sceneOf(`${base}item {\n ${item}\n}\n`))).toThrow(UnsupportedScene);
    }
    // Brightness goes into the pigment only while there is no ambient light to carry it too.
    expect(sceneToPov(sceneOf(`${base}item {\n type sphere\n brightness 20\n}\n`))).toContain('rgb <1.2, 1.2, 1.2>');
    const ambient = 'global {\n l_color ffffff\n l_intensity 10\n}\n';
    expect(() => sceneToPov(sceneOf(`${ambient}${base}item {\n type sphere\n brightness 20\n}\n`))).toThrow(UnsupportedScene);
    // A cone is written, but its shading is only near ours, and the writer says so.
    expect(writePov(sceneOf(`${base}item {\n type cone\n}\n`)).approximations).toHaveLength(1);
    expect(writePov(sceneOf(sphereSeriesScene(10))).approximations).toEqual([]);
    expect(() => sceneToPov(sceneOf('item {\n type sphere\n}\n'))).toThrow(UnsupportedScene);
    expect(() => sceneToPov(sceneOf(`global {\n highdef 2\n}\n${base}item {\n type sphere\n}\n`))).toThrow(UnsupportedScene);
  });

  it("reads POV-Ray's times and ray counts from its statistics", () => {
    const stderr = [
      '  Parse Time:       0 hours  0 minutes  1 seconds (1.234 seconds)',
      '  Bounding Time:    0 hours  0 minutes  0 seconds (0.056 seconds)',
      'Rays:             307200   Saved:                 0   Max Level: 3/11',
      'Shadow Ray Tests:            307200   Succeeded:                 46732',
      'Reflected Rays:           1200',
      '  Trace Time:       0 hours  1 minutes  2 seconds (62.500 seconds)',
    ].join('\n');
    expect(parsePovStats(stderr)).toEqual({
      traceMs: 62500,
      parseMs: 1234,
      boundingMs: 56,
      rays: 307200,
      shadowTests: 307200,
      reflectedRays: 1200,
      transmittedRays: 0,
      refractedRays: 0,
      maxLevel: '3/11',
    });
  });
});
