/**
 * What both hosts' loaders of the files a scene names share: how a failure travels, what a kind
 * of file (textures, meshes) brings of its own, and the one size rule.
 */

/** A file that could not be used, and why: data for the compiler, which reports it where the path is written. */
export type AssetFailure = { readonly error: string };

/**
 * What differs between kinds of file: how big one may be, and how its bytes become a load.
 * `Decoded` is what `decode` returns: a browser host may decode asynchronously (`Promise`).
 */
export interface AssetKind<Load, Decoded = Load | AssetFailure> {
  /** What the files are, in messages ("textures"). */
  readonly noun: string;
  readonly maxBytes: number;
  decode(bytes: Uint8Array): Decoded;
}

/** Why a file of `length` bytes is not read when at most `limit` are, or null when it may be: a file past its kind's limit is not read. */
export function fileTooLarge(length: number, limit: number): AssetFailure | null {
  return length > limit ? { error: `the file is ${length} bytes, more than the limit of ${limit}` } : null;
}
