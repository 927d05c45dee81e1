/**
 * Run by tests/unit/kernel.test.ts in a child process: removes `WebAssembly` from the global
 * scope before the tracer is loaded, as in a host that has none, then renders the project scene
 * named on the command line with the engine the tracer picks by itself, and prints one JSON line:
 * that engine, its ray counts and the samples' bytes (base64).
 */

export {};

Reflect.deleteProperty(globalThis, 'WebAssembly');
const { loadSceneFile } = await import('../../src/node/load-scene.ts');
const { defaultEngine, renderSamples } = await import('../../src/tracer/index.ts');
const { packed } = await loadSceneFile(process.argv[2]);
const { image, rays } = renderSamples(packed!);
console.log(JSON.stringify({ engine: defaultEngine(), hasWebAssembly: 'WebAssembly' in globalThis, rays, samples: Buffer.from(image.samples).toString('base64') }));
