/**
 * The packed scene's memory layout: every record, field, stride and tag the tracer reads, defined
 * once. The packer writes it, hosts read it through typed arrays (`pack/packed-scene.ts`), and the
 * WebAssembly kernel (`kernel/assembly/`, compiled by AssemblyScript from this very file) reads it
 * with loads at the same offsets. So this file imports nothing and holds only constant enums and
 * numbers: the subset both compilers accept.
 *
 * A packed scene is one buffer of sections, each starting on an 8-byte boundary:
 *
 *   header   HEADER_FIELDS numbers (f64): image, camera and counts, then the sections' offsets
 *   lights   LIGHT_STRIDE numbers (f64) per light
 *   items    ITEM_STRIDE numbers (f64) per drawn item
 *   nodes    NODE_STRIDE numbers (f64) per hierarchy node
 *   leaves   one i32 item index per item in a leaf, leaf by leaf
 *   unbound  one i32 item index per item the hierarchy cannot hold, in drawn order
 *   pairs    PAIR_STRIDE numbers (f64) per pair of unbounded items the kernel tests two at a time
 *            (on a 16-byte boundary, for its vector loads)
 *   unpaired one i32 item index per unbounded item in no pair
 *   textures TEXTURE_STRIDE numbers (f64) per texture
 *   lattice  LATTICE_BYTES bytes: the noise's permutation, written twice
 *   texels   4 bytes (RGBA) per texel of every texture, one after another
 *   meshes   MESH_STRIDE numbers (f64) per triangle mesh (on a 16-byte boundary)
 *   mesh data per mesh, in object space: its hierarchy's node blocks (MESH_NODE_BYTES each, f32
 *            boxes and i32 children: `MeshNodeField`, on a 16-byte boundary), its vertices (3 f64
 *            each), their normals (3 f64 each, only when an item draws it smooth) and texture
 *            coordinates (2 f64 each, only when it has them and an item's texture or checkerboard
 *            reads them), then its triangles (3 i32 vertex indices each, in leaf order: a leaf is
 *            a contiguous range of them), each part on an 8-byte boundary
 *
 * Offsets of sections are in bytes from the start of the scene; offsets of fields are in numbers
 * from the start of their record. Outside `src/tracer/` nothing reads these: hosts use the
 * accessors of `pack/packed-scene.ts`.
 */

/** The closed set of shapes, as the tracer dispatches on them. */
export const enum ShapeTag {
  Plane = 0,
  Sphere = 1,
  Cylinder = 2,
  Cone = 3,
  Portal = 4,
  /** A triangle mesh, drawn through its own hierarchy in object space. */
  Mesh = 5,
}

/** Perlin post-functions, with the numbers the language's `pnoise` key gives them. */
export const enum NoiseTag {
  None = 0,
  Plain = 1,
  Rings = 2,
  Cosine = 3,
}

/** Fields of the header (f64 each). Counts and offsets are whole numbers. */
export const enum Header {
  /** The shown image, in pixels. */
  Width = 0,
  Height = 1,
  /** The traced buffer (`width·u × height·u` samples). */
  BufferWidth = 2,
  BufferHeight = 3,
  /** `highdef u`. */
  Supersample = 4,
  /** `highdef … n`: extra jittered rays per sample. */
  RandomRays = 5,
  Distscreen = 6,
  MaxBounces = 7,
  /** Ambient light colour × intensity (3). */
  Ambient = 8,
  /** The eye's world position (3). */
  EyePosition = 11,
  /** worldFromCamera rotation, row-major 3×3 (9). */
  EyeRotation = 14,
  /** Seeds the random rays. */
  Seed = 23,
  LightCount = 24,
  ItemCount = 25,
  NodeCount = 26,
  /** Items in the leaves of the hierarchy. */
  LeafItemCount = 27,
  UnboundedCount = 28,
  TextureCount = 29,
  TexelBytes = 30,
  /** Byte offsets of the sections, from the start of the scene. */
  LightsAt = 31,
  ItemsAt = 32,
  NodesAt = 33,
  LeavesAt = 34,
  UnboundedAt = 35,
  TexturesAt = 36,
  LatticeAt = 37,
  TexelsAt = 38,
  /** The whole scene's length in bytes. */
  ByteLength = 39,
  /** Pairs of unbounded items (see `PairField`), and the unbounded items in none. */
  PairCount = 40,
  UnpairedCount = 41,
  PairsAt = 42,
  UnpairedAt = 43,
  /** The most secondary rays (reflected or passed through) one camera ray's tree may hold. */
  RayTreeLimit = 44,
  /** Where each pixel's camera rays go: a `SamplingTag` (`global.sampling`). */
  Sampling = 45,
  /** `sampling_threshold`: the 8-bit colour step past which the adaptive pass refines a pixel. */
  SamplingThreshold = 46,
  /** Triangle meshes: their records (`MeshField`) and the data they point into. */
  MeshCount = 47,
  MeshesAt = 48,
  MeshDataAt = 49,
  MeshDataBytes = 50,
  /**
   * The sampling as the tracer and the hosts read it, derived once by the packer from the keys
   * above (`samplingFacts` of `pack/sampling-facts.ts`). k: rays per sample along each axis.
   */
  SamplingGrid = 51,
  /** Where the rays of passes 32…1 go: a `SamplingTag` (adaptive's centre ray is `Middle`). */
  PassSampling = 52,
  /** Rays each sample of passes 32…1 traces. */
  RaysPerSample = 53,
  /** Buffer samples per pixel along each axis: the camera's scale. */
  BufferScale = 54,
  /** 1 when the adaptive refine pass runs, else 0. */
  Refines = 55,
  /**
   * The light transport (`global.integrator`): an `IntegratorTag`. Everything below is read only
   * by the path integrator; a Whitted scene leaves it at its defaults and renders as before.
   */
  Integrator = 56,
  /** `spp`: samples per pixel to accumulate. */
  SamplesPerPixel = 57,
  /** `bounces`: the most scattering events on a path (0: only emitters are seen). */
  PathBounces = 58,
  /** The environment's linear radiance: `sky` decoded from sRGB × `sky_power` (3). */
  Sky = 59,
  /** 2^`exposure`: the kernel scales each path sample's radiance by it before rounding and summing it (`PathSumField`). */
  ExposureScale = 62,
  /** The eye's thin lens: `aperture` (its radius, scene units; 0 for a pinhole) and `focus` (distance along the view axis). */
  LensRadius = 63,
  FocusDistance = 64,
}
export const HEADER_FIELDS = 65;

/** The light transport a scene asks for (`global.integrator`). */
export const enum IntegratorTag {
  /** The 2012 model: direct light from points and discs, perfect mirrors, flat ambient. */
  Whitted = 0,
  /** Unidirectional path tracing with next-event estimation and multiple importance sampling. */
  Path = 1,
}

/**
 * Where a sample's camera rays go, with the numbers the packer writes for the `sampling` key's
 * words. k is `highdef u` (at least 1): every strategy but `Corner` traces one buffer sample per
 * pixel (per buffer cell for u < 1), the mean of its rays.
 */
export const enum SamplingTag {
  /** The 2012 behaviour: u×u samples per pixel, each at its integer corner plus `highdef n` random rays. */
  Corner = 0,
  /** One ray through the pixel's centre. */
  Middle = 1,
  /** k×k rays at the centres of a regular k×k subdivision of the pixel. */
  Grid = 2,
  /** k×k rays at uniform random points of the pixel. */
  Random = 3,
  /** One uniform random ray in each of the pixel's k×k strata. */
  Jittered = 4,
  /** One centre ray, then (the refine pass) k×k jittered rays where a pixel differs from a neighbour. */
  Adaptive = 5,
}

/**
 * The side of a tile of the adaptive refine pass, in samples: it bounds the kernel's scratch of
 * centre colours, which holds a tile and its one-sample border.
 */
export const REFINE_TILE_SIDE = 64;

/** Fields of a light (f64 each). */
export const enum LightField {
  /** World position (3). */
  Position = 0,
  /** Colour × intensity (3). */
  Color = 3,
  /** `size`: the diameter of the disc the light is, facing the point it lights; 0 for a point light. */
  Size = 6,
  /** `samples`: shadow rays per hit towards the disc (1 for a point light). */
  Samples = 7,
  /**
   * Path mode: the light's linear radiant intensity per steradian (3), its colour decoded from
   * sRGB × its intensity share × `power`. A light with `size` is a disc of the same total power.
   */
  RadiantIntensity = 8,
}
export const LIGHT_STRIDE = 11;

/**
 * Fields of a drawn item (f64 each). What a hit test reads comes first, so a candidate that is
 * not kept touches only the record's first cache lines; what shading reads follows.
 */
export const enum ItemField {
  /** A `ShapeTag`. */
  Shape = 0,
  /** objectFromWorld, row-major 3×4 (the affine matrix's last row is implied) (12, `MatrixField`). */
  ObjectFromWorld = 1,
  /** The radius key squared. */
  RadiusSquared = 13,
  /** The radius key as written (for the cone: its k, the slope of r² = k·z²). */
  Radius = 14,
  /** Bits 0, 1, 2: the x, y, z axis is cut by the limits. */
  LimitAxes = 15,
  /** Object-space xmin xmax ymin ymax zmin zmax (6). */
  Limits = 16,
  /** 1 when some texel of the item's texture has alpha 0: its hit test must look it up. */
  TextureHasHoles = 22,
  /**
   * 1 for a sphere that can be hit in world space: its transform keeps shapes (rotation,
   * translation, uniform scale) and it has no limits and no texture holes.
   */
  WorldSphere = 23,
  /** With WorldSphere: the centre in world space (3) and the world radius squared. */
  WorldCentre = 24,
  WorldRadiusSquared = 27,
  /** worldFromObject, row-major 3×4 (12, `MatrixField`). */
  WorldFromObject = 28,
  /** Colour and second colour (checkerboard, noise), RGB in [0, 1] (3 + 3). */
  Color = 40,
  Color2 = 43,
  /** Fractions in [0, 1]; brightness and intensity may exceed 1. */
  Reflect = 46,
  Opacity = 47,
  Brightness = 48,
  Intensity = 49,
  /** Checker square size, or 0 for none. */
  CheckerSize = 50,
  /** Index of the item's texture, or −1. */
  Texture = 51,
  TextureRepeat = 52,
  TextureScale = 53,
  /** A `NoiseTag`, then the noise's base frequency, octave count and persistence. */
  NoiseMode = 54,
  NoiseFrequency = 55,
  NoiseOctaves = 56,
  NoisePersistence = 57,
  /** Index of the paired portal, or −1. */
  PortalPartner = 58,
  /**
   * `refract_index`: the index of refraction of what the item encloses (its outward side is air,
   * or the medium around it), or 0 for none: light through it goes straight on, as in 2012.
   */
  RefractIndex = 59,
  /** Index of the mesh a mesh item draws (its record in the meshes section), or −1. */
  Mesh = 60,
  /** 1 when a mesh item interpolates its vertex normals (`smooth 1`), 0 for flat faces. */
  Smooth = 61,
  /**
   * Path mode only (a Whitted scene leaves these 0). The linear radiance the item emits towards
   * its outward side: `emit` decoded from sRGB × `emit_power` (3).
   */
  Emission = 62,
  /** Path mode: the GGX α of the reflective share, (`roughness`/100)²; 0 for a perfect mirror. */
  Roughness = 65,
  /**
   * Path mode: the item's linear diffuse albedo (and its checkerboard's or noise's second), its
   * colours decoded from sRGB × `intensity`/100, each channel at most 1 (3 + 3). Textures' texels
   * stay sRGB bytes; the kernel decodes them.
   */
  Albedo = 66,
  Albedo2 = 69,
}
export const ITEM_STRIDE = 72;

/**
 * The numbers of a row-major 3×4 affine matrix (`ItemField.ObjectFromWorld`, `WorldFromObject`,
 * `PairField.ObjectFromWorld`), from its first: row r, column c is `r·4 + c`; column W is the
 * translation, which a direction does not take.
 */
export const enum MatrixField {
  XX = 0, XY = 1, XZ = 2, XW = 3,
  YX = 4, YY = 5, YZ = 6, YW = 7,
  ZX = 8, ZY = 9, ZZ = 10, ZW = 11,
}

/**
 * Room in the medium stack (the refracting items a ray is inside, innermost last): a ray enters
 * at most one item per bounce, and `max_reflect` is at most 100 (`MAX_BOUNCES`), so the camera
 * ray's tree never holds more than 100 at once. A test holds it above `MAX_BOUNCES`.
 */
export const MEDIUM_STACK_DEPTH = 104;

/**
 * Fields of a hierarchy node (f64 each). Node 0 is the root. An inner node's first child follows
 * it; its second child is at `Next`.
 */
export const enum NodeField {
  /** The node's world box: min xyz, max xyz (3 + 3). */
  Min = 0,
  Max = 3,
  /** A leaf's first entry in the leaves section, or an inner node's second child. */
  Next = 6,
  /** A leaf's item count (≥ 1), or for an inner node −1 − its split axis (0, 1, 2). */
  Kind = 7,
}
export const NODE_STRIDE = 8;
/** The deepest the hierarchy is built, which bounds a traversal's stack. */
export const MAX_BVH_DEPTH = 64;

/**
 * What the two items of a pair are: both of one kind, tested by the same arithmetic. Only items
 * with no limits and no texture holes are paired, so a root that counts is a hit.
 */
export const enum PairKind {
  /** Planes: decided on the object-space z row alone. */
  Plane = 0,
  /** Cylinders: decided on the object-space x and y rows alone. */
  Cylinder = 1,
  /** Spheres hit in world space (`ItemField.WorldSphere`). */
  WorldSphere = 2,
}

/**
 * Fields of a pair of unbounded items, in structure-of-arrays form: each field is two numbers
 * (f64), lane 0 for the first item, lane 1 for the second, so that the kernel loads a field of
 * both items as one f64x2 vector. Field indices count such lane pairs (16 bytes each). The values
 * are copies of the items' own fields (`ItemField`), so each lane computes what the item's
 * scalar hit test computes, operation for operation.
 */
export const enum PairField {
  /** A `PairKind` in both lanes. */
  Kind = 0,
  /** The items' indices. */
  Item = 1,
  /** objectFromWorld, row-major 3×4 (12): `ItemField.ObjectFromWorld`. */
  ObjectFromWorld = 2,
  /** `ItemField.RadiusSquared`, or for world spheres `ItemField.WorldRadiusSquared`. */
  RadiusSquared = 14,
  /** World spheres: `ItemField.WorldCentre` (3). */
  WorldCentre = 15,
}
/** Numbers (f64) per pair: 18 fields of two lanes. */
export const PAIR_STRIDE = 36;

/**
 * Fields of a block of a mesh hierarchy's wide node, in 4-byte words from the block's start. A
 * block holds `MESH_NODE_WIDTH` child slots, and each field holds one value per slot, slot by slot,
 * so the kernel loads a field of all four as one f32x4 vector and tests the four children's slabs
 * at once. A node is 1 to `MESH_NODE_BLOCKS` consecutive blocks (its slots, block by block), and
 * the slot that points at it says how many: a ray's walk is a chain of dependent reads, a node
 * per level, and a node of several blocks is several levels of four-wide nodes read at once.
 * Node 0, the root, starts at block 0.
 *
 * A slot's box is f32, rounded outward from its triangles' f64 corners (min down, max up), so it
 * holds every point of them: the boxes only decide what is culled, and the kernel's f32 slab test
 * widens its interval by its own rounding (`meshes.ts`), so a triangle whose hit counts is always
 * tested, in f64, and every hit is the one a test of every triangle finds. An empty slot's box is
 * inverted (min +∞, max −∞), which every ray misses.
 */
export const enum MeshNodeField {
  /** Per slot: the child's box, min and max on x, then y, then z (4 f32 each). */
  MinX = 0,
  MaxX = 4,
  MinY = 8,
  MaxY = 12,
  MinZ = 16,
  MaxZ = 20,
  /** Per slot (i32): an inner child's first block, or a leaf's first triangle (leaf order). */
  Child = 24,
  /** Per slot (i32): minus the blocks of an inner child's node (below 0, so never a leaf's), else the leaf's triangle count (0 for an empty slot). */
  Count = 28,
}
/** Child slots per block of a mesh node. */
export const MESH_NODE_WIDTH = 4;
/** Bytes of a block of a mesh node: 32 words. */
export const MESH_NODE_BYTES = 128;
/** The most blocks a mesh node has: `MESH_NODE_WIDTH` times as many slots. */
export const MESH_NODE_BLOCKS = 4;
/** `MeshNodeField.Count` of a slot that holds an inner node of one block; one of b blocks has −b. */
export const MESH_INNER_CHILD = -1;
/** The deepest a mesh's wide hierarchy is, which bounds a walk's stack (all but one of a node's slots per level, and the root). */
export const MAX_MESH_DEPTH = 64;

/**
 * Fields of a triangle mesh's record (f64 each). Offsets are in bytes from the start of the mesh
 * data section; several items may draw one mesh, which is packed once. Its hierarchy is built
 * over its triangles in object space (`pack/mesh-bvh.ts`), in the `MeshNodeField` layout.
 */
export const enum MeshField {
  /** Wide nodes (`MeshNodeField`), 0 for a mesh with no triangles. */
  NodeCount = 0,
  NodesAt = 1,
  TriangleCount = 2,
  /** 3 i32 vertex indices per triangle. */
  TrianglesAt = 3,
  VertexCount = 4,
  /** xyz per vertex (f64). */
  VerticesAt = 5,
  /** Unit normal per vertex (3 f64), or −1 when no item draws the mesh smooth. */
  NormalsAt = 6,
  /** uv per vertex (2 f64), or −1 when the mesh has none or no item reads them. */
  UvsAt = 7,
  /** The mesh's object-space box: min xyz, max xyz (3 + 3). */
  Min = 8,
  Max = 11,
  /** The blocks of the root node (`MeshNodeField`), which starts at block 0. */
  RootBlocks = 14,
}
export const MESH_STRIDE = 15;
/** Bytes of a mesh triangle: 3 i32 vertex indices. */
export const TRIANGLE_BYTES = 12;
/** Bytes of a mesh vertex's position or normal (3 f64), and of its texture coordinates (2 f64). */
export const VERTEX_BYTES = 24;
export const UV_BYTES = 16;

/** Fields of a texture (f64 each). */
export const enum TextureField {
  /** Offset of its first texel in the texels section, in texels. */
  FirstTexel = 0,
  Width = 1,
  Height = 2,
}
export const TEXTURE_STRIDE = 3;

/** The noise's permutation of 0…255, written twice so that `p[p[x] + y]` never wraps. */
export const LATTICE_BYTES = 512;

/**
 * Constants of the seeded random choices and the soft lights' sample pattern, here because both
 * tracers must use the same bits (the kernel compiles this file too).
 */
/** Mixed into the jitter's second axis, so that its two offsets are not the same hash. */
export const JITTER_SECOND_AXIS_SALT = 0x5bd1e995;
/** Mixed into the hash of a soft light's sample pattern, so that it is not the jitter's. */
export const SOFT_SHADOW_SALT = 0x2f6b3c1d;
/** The golden angle, π(3 − √5) radians, the sunflower pattern's turn per point, written out. */
export const GOLDEN_ANGLE = 2.399963229728653;

/**
 * A path tile's result (`tracePathTile`): per traced pixel, in `forEachSample` order, the sums
 * over its samples of their linear radiance × 2^exposure and of their luminance squared
 * (f64 each). Each sample's R, G and B are rounded to a whole multiple of `PATH_SUM_QUANTUM`
 * before they are added, so every sum is exact and the same in any order: any split of a pixel's
 * samples among tiles, passes and workers gives the same bytes.
 */
export const enum PathSumField {
  Red = 0,
  Green = 1,
  Blue = 2,
  LuminanceSquared = 3,
}
export const PATH_SUM_FIELDS = 4;
/**
 * The luminance of linear sRGB radiance, Y = 0.2126 R + 0.7152 G + 0.0722 B (ITU-R BT.709, the
 * primaries sRGB shares): what `PathSumField.LuminanceSquared` squares, and what the host's noise
 * estimate takes the mean of.
 */
export const LUMINANCE_RED = 0.2126;
export const LUMINANCE_GREEN = 0.7152;
export const LUMINANCE_BLUE = 0.0722;
export const PATH_SUM_QUANTUM = 1.52587890625e-5; // 2^-16

/** Bytes per traced sample in a tile's result: R, G, B; then, apart, an i32 item id per sample. */
export const SAMPLE_BYTES = 3;
export const ITEM_ID_BYTES = 4;

/*
 * Constants of the tracer's arithmetic, which the kernel reads from here.
 */
/** How far a secondary ray starts off its surface, so that it does not hit that surface again. */
export const SURFACE_OFFSET = 1e-4;
/** Below this |a| a quadratic is solved as linear (a ray parallel to a cylinder's axis, a cone's side). */
export const LINEAR_EPSILON = 1e-12;
/** Checkerboards map like a 500×500 texture. */
export const CHECKER_IMAGE_SIDE = 500;
/** Portal rims fade in over this many squared units from the ellipse's edge. */
export const PORTAL_RIM_FALLOFF = 2000;

/**
 * A world ray a host hands the kernel's probes (f64 each, in the kernel's memory): its origin and
 * unit direction (3 + 3).
 */
export const enum RayField {
  Origin = 0,
  Direction = 3,
}
export const RAY_FIELDS = 6;
/**
 * A ray of a batch the kernel casts with no shading (`castRays`, for benchmarks against other
 * tracers on the very same rays): a `RayField` ray, then the distance a hit must lie before
 * (∞ for a nearest-hit query; a shadow ray's is its light's distance less `SURFACE_OFFSET`).
 */
export const CAST_RAY_FIELDS = 7;
/** Where a cast ray's reach lies, after its `RAY_FIELDS`. */
export const CAST_REACH = RAY_FIELDS;

/**
 * The kernel's answer to a probe of one world ray (f64 each): `PROBE_FIELDS` numbers, then one
 * per light of the scene. On a miss only `Item` (−1) is written.
 */
export const enum ProbeField {
  /** The drawn item hit (its index: ungrouped items, then group copies), or −1. */
  Item = 0,
  /** Distance along the unit world ray. */
  T = 1,
  /** The hit point in world space and in the item's object space (3 + 3). */
  Point = 2,
  ObjectPoint = 5,
  /** The unit world normal, as shading reads it (3). */
  Normal = 8,
  /** For a mesh item: the packed triangle hit (leaf order), else −1; and its vertices' barycentric weights, else 0 (1 + 3). */
  Triangle = 11,
  Weights = 12,
  /**
   * Per light, from here on: the share of it the hit point sees, as shading's shadow rays see it
   * (1 or 0 for a point light, the visible fraction of a disc). At a portal shading gathers light
   * at its partner's exit point instead; the probe reports the hit point's.
   */
  LightShares = 15,
}
export const PROBE_FIELDS = 15;
