/**
 * A scene in a link: the whole text, deflated (`CompressionStream('deflate-raw')`) and written
 * base64url into the fragment, `#scene=…`, so a link carries a scene to anyone without a server.
 * Reading one back is guarded like any input: a link too long, not base64url, not a deflate
 * stream, inflating past the size limit (read in a stream and stopped there, so a small link
 * cannot unpack into gigabytes) or not UTF-8 text is refused with a message, and nothing loads.
 */

/** The fragment's prefix. */
export const SHARE_PREFIX = 'scene=';

/**
 * The longest link accepted, in characters of its fragment: browsers keep fragments of a few
 * megabytes, but a link is pasted into chats and mails; a scene that needs more is a file.
 */
export const MAX_SHARE_LINK_LENGTH = 1_000_000;

/**
 * The longest link, in characters, that most sites, chats and mail programs keep whole: a longer
 * one is still made (browsers open it), but the page says how long it is and offers Download.
 */
export const LONG_LINK_LENGTH = 8000;

/** The longest scene text a link may unpack to (a large generated scene belongs in a file). */
export const MAX_SHARED_SCENE_LENGTH = 4 * 1024 * 1024;

const toBase64Url = (bytes: Uint8Array) => {
  let binary = '';
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
};

function fromBase64Url(text: string): Uint8Array<ArrayBuffer> | null {
  if (!/^[A-Za-z0-9_-]*$/.test(text) || text.length % 4 === 1) return null;
  const binary = atob(text.replace(/-/g, '+').replace(/_/g, '/') + '='.repeat((4 - (text.length % 4)) % 4));
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

async function readAll(stream: ReadableStream<Uint8Array>, limit: number): Promise<Uint8Array | 'too large'> {
  const reader = stream.getReader();
  const chunks: Uint8Array[] = [];
  let length = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    length += value.length;
    if (length > limit) {
      await reader.cancel();
      return 'too large';
    }
    chunks.push(value);
  }
  const all = new Uint8Array(length);
  let at = 0;
  for (const chunk of chunks) {
    all.set(chunk, at);
    at += chunk.length;
  }
  return all;
}

/** The fragment (`scene=…`, without `#`) that carries `text`. */
export async function shareFragment(text: string): Promise<string> {
  const deflated = new Blob([new TextEncoder().encode(text)]).stream().pipeThrough(new CompressionStream('deflate-raw'));
  const bytes = await readAll(deflated, Number.MAX_SAFE_INTEGER);
  return SHARE_PREFIX + toBase64Url(bytes as Uint8Array);
}

/** The scene text of a `scene=…` fragment, or why there is none (a message for the user). */
export async function readShareFragment(fragment: string): Promise<{ text: string } | { error: string }> {
  const payload = fragment.startsWith(SHARE_PREFIX) ? fragment.slice(SHARE_PREFIX.length) : fragment;
  if (payload.length > MAX_SHARE_LINK_LENGTH) {
    return { error: `the shared link is ${payload.length} characters long, more than the limit of ${MAX_SHARE_LINK_LENGTH}; share the scene as a file instead` };
  }
  const bytes = fromBase64Url(payload);
  if (!bytes || bytes.length === 0) return { error: 'the shared link is damaged (it is not the base64url text of a scene); nothing was loaded' };
  let inflated: Uint8Array | 'too large';
  try {
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate-raw'));
    inflated = await readAll(stream, MAX_SHARED_SCENE_LENGTH * 3); // UTF-8 takes at most 3 bytes per UTF-16 unit
  } catch {
    return { error: 'the shared link is damaged (its scene does not unpack); nothing was loaded' };
  }
  if (inflated === 'too large') return { error: `the shared scene unpacks to more than ${MAX_SHARED_SCENE_LENGTH} characters, the limit for a link; nothing was loaded` };
  let text: string;
  try {
    text = new TextDecoder('utf-8', { fatal: true }).decode(inflated);
  } catch {
    return { error: 'the shared link is damaged (its scene is not UTF-8 text); nothing was loaded' };
  }
  if (text.length > MAX_SHARED_SCENE_LENGTH) return { error: `the shared scene is longer than ${MAX_SHARED_SCENE_LENGTH} characters, the limit for a link; nothing was loaded` };
  return { text };
}
