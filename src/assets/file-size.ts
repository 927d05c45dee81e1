/** The one size rule for files a scene names, in both hosts: a file past its kind's limit is not read. */

/** Why a file of `length` bytes is not read when at most `limit` are, or null when it may be. */
export function fileTooLarge(length: number, limit: number): { readonly error: string } | null {
  return length > limit ? { error: `the file is ${length} bytes, more than the limit of ${limit}` } : null;
}
