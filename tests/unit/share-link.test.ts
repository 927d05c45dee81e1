import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { MAX_SHARED_SCENE_LENGTH, MAX_SHARE_LINK_LENGTH, readShareFragment, shareFragment } from '../../src/app/share-link.ts';

const welcome = readFileSync(new URL('../../scenes/welcome.rt', import.meta.url), 'utf8');

describe('a scene in a link', () => {
  it('comes back exactly, and compressed', async () => {
    const fragment = await shareFragment(welcome);
    expect(fragment).toMatch(/^scene=[A-Za-z0-9_-]+$/);
    expect(fragment.length).toBeLessThan(welcome.length * 0.6);
    expect(await readShareFragment(fragment)).toEqual({ text: welcome });
  });

  it('carries any text: CRLF, tabs, non-ASCII, astral characters, the empty scene', async () => {
    await fc.assert(
      fc.asyncProperty(fc.string({ unit: 'grapheme', maxLength: 300 }), async (text) => {
        expect(await readShareFragment(await shareFragment(text))).toEqual({ text });
      }),
      { numRuns: 100 },
    );
    expect(await readShareFragment(await shareFragment('item {\r\n\ttype sphere # ☀ 𝄞\r\n}\r\n'))).toEqual({ text: 'item {\r\n\ttype sphere # ☀ 𝄞\r\n}\r\n' });
  });

  it.each([
    ['not base64url', 'scene=ab$cd', 'is damaged (it is not the base64url text of a scene)'],
    ['empty', 'scene=', 'is damaged'],
    ['not a deflate stream', 'scene=SGVsbG8sIHdvcmxkIQ', 'does not unpack'],
    ['too long', `scene=${'A'.repeat(MAX_SHARE_LINK_LENGTH + 1)}`, 'more than the limit of'],
  ])('is refused with a message when %s', async (_, fragment, message) => {
    const result = await readShareFragment(fragment);
    expect('error' in result && result.error).toContain(message);
  });

  it('is refused when truncated, as a link cut by a mail program is', async () => {
    const fragment = await shareFragment(welcome);
    const result = await readShareFragment(fragment.slice(0, fragment.length - 40));
    expect('error' in result).toBe(true);
  });

  it('stops unpacking at the size limit: a small link cannot inflate into gigabytes', async () => {
    // Twenty megabytes of one character deflate to a few kilobytes.
    const bomb = await shareFragment('#'.repeat(5 * MAX_SHARED_SCENE_LENGTH));
    expect(bomb.length).toBeLessThan(100_000);
    const result = await readShareFragment(bomb);
    expect('error' in result && result.error).toContain(`more than ${MAX_SHARED_SCENE_LENGTH} characters`);
  });

  it('is refused when it does not unpack to UTF-8', async () => {
    const stream = new Blob([new Uint8Array([0x69, 0xff, 0xfe, 0x20])]).stream().pipeThrough(new CompressionStream('deflate-raw'));
    const bytes = new Uint8Array(await new Response(stream).arrayBuffer());
    const fragment = `scene=${Buffer.from(bytes).toString('base64url')}`;
    const result = await readShareFragment(fragment);
    expect('error' in result && result.error).toContain('not UTF-8 text');
  });
});
