/**
 * The scene language: text → syntax tree → scene graph. Knows text and meaning, nothing of rays.
 */
export { parse } from './parse.ts';
export type { ParseResult } from './scene-parse.ts';
export { buildScene, buildParsedScene, buildSceneWith, type BuiltScene, type AssetLoader, type AssetLoaders, type MeshLoader, type TextureLoader } from './build-scene.ts';
export { SceneDocument, type TextChange } from './document.ts';
export { compile, type CompileOptions, type CompileResult } from './compile.ts';
export { CompileCache, MAX_DRAWN_ITEMS } from './item-templates.ts';
export { MAX_TRACED_SAMPLES, MAX_TRACED_SAMPLES_SIDE } from './compile-checks.ts';
export {
  assetRequests,
  textureRequests,
  meshRequests,
  type TextureLoad,
  type TextureRequest,
  type AssetRequest,
  type MeshLoad,
  type MeshProblem,
  type MeshRequest,
} from './asset-loads.ts';
export { printScene } from './print.ts';
export { PickMapReceiver, PickMapSender, pickMapOf, sameNumbers, type PickMap, type PickMapUpdate } from './pick-map.ts';
export { formatDiagnostic, hasErrors, LineIndex, type Diagnostic, type Severity } from './diagnostics.ts';
export {
  BLOCKS,
  KEYS,
  MAX_IMAGE_SIDE,
  MAX_SCENE_LENGTH,
  MAX_TREE_RAYS,
  MAX_SAMPLING_GRID,
  MAX_SAMPLES_PER_PIXEL,
  INTEGRATORS,
  SAMPLING_STRATEGIES,
  SHAPE_TYPES,
  blockSpec,
  keySpec,
  keysOf,
  describeExpected,
  type BlockName,
  type KeySpec,
  type IntegratorName,
  type SamplingStrategy,
  type ShapeType,
} from './keys.ts';
export type { Block, Entry, SceneAst, Span } from './ast.ts';
export * from './scene-graph.ts';
export {
  MAX_EXPORT_SUPERSAMPLE,
  largestWidth,
  resizeScene,
  resizedSettings,
  type ImageResize,
  type ImageSize,
  type ResizedSettings,
  type SizedScene,
} from './image-resize.ts';
